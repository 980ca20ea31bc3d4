"""Series on a Ray cluster: the series' matches split into parts, each a Ray task placed
with the ``SPREAD`` strategy on whatever cluster ``ray.init()`` reached, and the parts'
matches reported whole by the same code that reports a series on one machine, so the
result is the one machine's, byte for byte.

    import ray, hymas.ray
    ray.init(address="auto")
    report = hymas.ray.series(1000, "hymas", "simple", seed=1)
    rows = hymas.ray.sweep("grid.toml")["rows"]         # hymas sweep run --grid, a task a part

Needs Ray (``pip install "./python[ray]"``); every node needs the same ``hymas`` package.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from hymas import _hymas
from hymas.matches import columns

__all__ = ["series", "series_json", "sweep", "sweep_json"]


def _ray():
    try:
        import ray
    except ImportError as error:
        raise ImportError('hymas.ray needs Ray: pip install "ray[default]" (or "./python[ray]")') from error
    return ray


def _play_part(first_seed: int, count: int, blue: str, yellow: str, minutes: float, league: str):
    """A Ray task: plays ``count`` matches from ``first_seed``; the node it ran on and each
    match's report."""
    ray = _ray()
    reports = _hymas.series_reports_json(count, blue, yellow, first_seed, minutes, league)
    return ray.get_runtime_context().get_node_id(), reports


def series_json(
    matches: int,
    blue: str = "hymas",
    yellow: str = "simple",
    *,
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
    parts: int | None = None,
) -> tuple[str, list[str]]:
    """Plays the series in ``parts`` Ray tasks (by default one per CPU of the cluster, at
    most one per match) and returns its report as the text ``hymas match --series N --json``
    prints (without the last newline), and the id of the node each part ran on, in part
    order. Part ``i`` of ``k`` plays the matches ``matches * (i - 1) // k`` to ``matches * i
    // k - 1``, as ``--part i/k`` does."""
    ray = _ray()
    if not 1 <= matches <= 10_000:
        raise ValueError(f"matches={matches}: a series is 1 to 10000 matches")
    if not ray.is_initialized():
        ray.init()
    if parts is None:
        parts = int(ray.cluster_resources().get("CPU", 1))
    if not 1 <= parts <= matches:
        raise ValueError(f"parts={parts}: a series of {matches} splits into 1 to {matches} parts")
    play = ray.remote(num_cpus=1, scheduling_strategy="SPREAD")(_play_part)
    bounds = [(matches * (i - 1) // parts, matches * i // parts) for i in range(1, parts + 1)]
    tasks = [play.remote(seed + start, end - start, blue, yellow, minutes, league) for start, end in bounds]
    done = ray.get(tasks)
    nodes = [node for node, _ in done]
    reports = [report for _, part in done for report in part]
    return _hymas.series_of_json(reports, blue, yellow, seed, minutes, league), nodes


def series(
    matches: int,
    blue: str = "hymas",
    yellow: str = "simple",
    *,
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
    parts: int | None = None,
) -> dict[str, Any]:
    """``hymas.series`` on a Ray cluster (see ``series_json``): the same dict, its lists of
    one record a match as NumPy columns."""
    text, _ = series_json(matches, blue, yellow, seed=seed, minutes=minutes, league=league, parts=parts)
    report = json.loads(text)
    for key in ("by_match", "blue_shots_by_match"):
        report[key] = columns(report[key])
    return report


def _play_cells(grid: str, config: str, first: int, count: int):
    """A Ray task: plays ``count`` cells of the grid from cell ``first``; the node it ran on
    and each row."""
    ray = _ray()
    rows = _hymas.grid_rows_json(grid, first, count, config)
    return ray.get_runtime_context().get_node_id(), rows


def sweep_json(grid: str | os.PathLike, *, config: str | os.PathLike | None = None, parts: int | None = None) -> tuple[str, list[str]]:
    """Plays the grid file ``grid`` (``hymas sweep run --grid``: a series for every
    combination of its settings and every seed) over the configuration file ``config``,
    split into ``parts`` Ray tasks of whole cells (by default one per CPU of the cluster,
    at most one per cell), and returns the text ``hymas sweep run --grid GRID --json``
    prints (without its last newline) and the node each part ran on."""
    ray = _ray()
    text = Path(grid).read_text()
    base = Path(config).read_text() if config is not None else ""
    cells = _hymas.grid_cells(text, base)
    if not ray.is_initialized():
        ray.init()
    if parts is None:
        parts = int(ray.cluster_resources().get("CPU", 1))
    parts = min(parts, cells)
    if parts < 1:
        raise ValueError(f"parts={parts}: a grid of {cells} cells splits into 1 to {cells} parts")
    play = ray.remote(num_cpus=1, scheduling_strategy="SPREAD")(_play_cells)
    bounds = [(cells * (i - 1) // parts, cells * i // parts) for i in range(1, parts + 1)]
    done = ray.get([play.remote(text, base, start, end - start) for start, end in bounds])
    nodes = [node for node, _ in done]
    rows = [row for _, part in done for row in part]
    return _hymas.grid_report_json(rows), nodes


def sweep(grid: str | os.PathLike, *, config: str | os.PathLike | None = None, parts: int | None = None) -> dict[str, Any]:
    """``hymas sweep run --grid GRID --json`` on a Ray cluster (see ``sweep_json``), as a
    dict: ``rows``, one a cell, each with its ``settings``, ``seed`` and ``series``."""
    text, _ = sweep_json(grid, config=config, parts=parts)
    return json.loads(text)
