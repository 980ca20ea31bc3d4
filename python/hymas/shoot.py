"""The paper's shooting experiment from Python."""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any

from hymas import _hymas

__all__ = ["reproduce"]


def reproduce(seed: int = 1, db: str | os.PathLike[str] | None = None, eval_trials: int = 3000) -> dict[str, Any]:
    """The experiment end to end, as ``hymas shoot reproduce --json`` prints it: 1000
    collection trials, rbf-paper and rbf-success trained on them, every policy on the same
    ``eval_trials`` evaluation scenarios. Its experiments are stored in the SQLite file
    ``db`` (a scratch file when None). Ctrl-C stops it between trials
    (``KeyboardInterrupt``); what is complete stays in ``db``."""
    if db is not None:
        return json.loads(_hymas.reproduce_json(os.fspath(db), seed, eval_trials))
    with tempfile.TemporaryDirectory(prefix="hymas-") as scratch:
        return json.loads(_hymas.reproduce_json(os.path.join(scratch, "hymas.db"), seed, eval_trials))
