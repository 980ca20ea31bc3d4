"""Matches from Python, with a Python team as a side."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from hymas import _hymas

__all__ = ["columns", "match", "series"]


def match(
    blue: Any = "hymas",
    yellow: Any = "simple",
    *,
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
) -> dict[str, Any]:
    """Plays one match at full speed and returns its report, the JSON ``hymas match --json``
    prints, as a dict.

    ``blue`` and ``yellow`` are ``"hymas"`` (the paper's architecture), ``"simple"`` (the
    nearest robot chases the ball), or, for one of them, any object with a method
    ``play(view) -> {number: (left, right)}``: every control cycle (60 a second) it gets
    the side's view and returns wheel speeds in m/s for its robots. The view is a dict:
    ``time``, ``time_left``, ``score`` (for, against), ``defends`` ("left" or "right"),
    ``ball`` ((x, y, vx, vy), or None before the camera has seen it), ``robots`` (its own:
    (number, x, y, theta, vx, vy)) and ``opponents`` ((x, y, theta)), all filtered from the
    camera, in m, rad and m/s. A robot it names no speeds for keeps its last command. An
    exception raised in ``play`` ends the match and is raised here, traceback kept.
    """
    return json.loads(_hymas.match_json(blue, yellow, seed, minutes, league))


def series(
    matches: int,
    blue: Any = "hymas",
    yellow: Any = "simple",
    *,
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
) -> dict[str, Any]:
    """Plays ``matches`` matches, seeds ``seed`` on, on every core, and returns the series
    report ``hymas match --series N --json`` prints, as a dict; the same whatever the
    number of cores. Its lists of one record a match, ``by_match`` (seed, both sides'
    goals and shots, blue's possession) and ``blue_shots_by_match``, come as columns: a
    dict of NumPy arrays, one value a match in seed order. The sides are ``"hymas"`` or
    ``"simple"``, or for one of them a Python team as ``match`` takes it. Ctrl-C stops it
    after the matches under way (``KeyboardInterrupt``).

    With a Python team the matches are played one after another on the calling thread
    (the team's ``play`` needs the GIL), by the same object in seed order: a team that
    keeps state between cycles sees a new match when ``view["time"]`` starts again."""
    if isinstance(blue, str) and isinstance(yellow, str):
        text = _hymas.series_json(matches, blue, yellow, seed, minutes, league)
    else:
        if not 1 <= matches <= 10_000:
            raise ValueError(f"matches={matches}: a series is 1 to 10000 matches")
        reports = [_hymas.match_json(blue, yellow, seed + k, minutes, league) for k in range(matches)]
        names = ["external" if not isinstance(side, str) else side for side in (blue, yellow)]
        text = _hymas.series_of_json(reports, names[0], names[1], seed, minutes, league)
    report = json.loads(text)
    for key in ("by_match", "blue_shots_by_match"):
        report[key] = columns(report[key])
    return report


def columns(records: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    """Records of the same keys (a series' ``by_match`` in the CLI's JSON) as a dict of
    NumPy arrays, one a key, in the records' order."""
    if not records:
        return {}
    return {key: np.array([r[key] for r in records]) for key in records[0]}
