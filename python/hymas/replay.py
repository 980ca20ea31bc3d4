"""Replays (``hymas match --record``, ``hymas sim run --record``) as NumPy arrays."""

from __future__ import annotations

import json
import os
from typing import Any

from hymas import _hymas

__all__ = ["read"]


def read(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The replay at ``path`` as columns: ``time`` (frames,), ``ball`` (frames, 4: x, y, vx,
    vy), ``robots`` (frames, robots, 6: x, y, theta, vx, vy, omega, NaN where a robot is not
    in a frame), ``ids`` (the robots of the first frame, "blue 0" ...) and ``header`` (a
    dict). A malformed line is a ``ValueError`` naming it; a missing file an ``OSError``."""
    replay = _hymas.read_replay(os.fspath(path))
    replay["header"] = json.loads(replay["header"])
    return replay
