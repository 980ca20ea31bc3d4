"""Matches from Python, with a Python team as a side."""

from __future__ import annotations

import json
from typing import Any

from hymas import _hymas

__all__ = ["match", "series"]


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
    blue: str = "hymas",
    yellow: str = "simple",
    *,
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
) -> dict[str, Any]:
    """Plays ``matches`` matches, seeds ``seed`` on, on every core, and returns the series
    report ``hymas match --series N --json`` prints, as a dict; the same whatever the
    number of cores. The sides are ``"hymas"`` or ``"simple"``. Ctrl-C stops it after the
    matches under way (``KeyboardInterrupt``)."""
    return json.loads(_hymas.series_json(matches, blue, yellow, seed, minutes, league))
