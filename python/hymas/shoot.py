"""The paper's shooting experiment from Python."""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any

from hymas import _hymas

__all__ = ["collect", "evaluate", "reproduce", "train"]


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


def collect(db: str | os.PathLike[str], seed: int = 1, trials: int = 1000) -> dict[str, Any]:
    """The paper's data collection (``hymas shoot collect``): ``trials`` random-angle trials
    stored in ``db`` as a ``collect`` experiment. Returns its ``experiment`` id and rate
    (``successes``, ``trials``, ``rate``, ``ci95_low``, ``ci95_high``)."""
    return json.loads(_hymas.collect_json(os.fspath(db), seed, trials))


def train(
    db: str | os.PathLike[str],
    policy: str = "rbf-success",
    *,
    experiment: int | None = None,
    seed: int = 1,
    out: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Trains ``policy`` (``rbf-paper`` or ``rbf-success``) on a collection experiment of
    ``db`` (the newest when None), as ``hymas shoot train`` does: ``{"model": the model
    file's contents, "training": how it was chosen, "experiment": id}``. With ``out``, the
    model is also written there, the file ``hymas shoot eval --model`` reads."""
    trained = json.loads(_hymas.train_json(os.fspath(db), policy, experiment, seed))
    if out is not None:
        with open(out, "w", encoding="utf-8") as file:
            json.dump(trained["model"], file)
    return trained


def evaluate(
    db: str | os.PathLike[str],
    policy: str,
    *,
    model: dict[str, Any] | str | os.PathLike[str] | None = None,
    seed: int = 1,
    trials: int = 300,
) -> dict[str, Any]:
    """Scores ``policy`` on ``trials`` evaluation scenarios (``hymas shoot eval``), stored in
    ``db``; ``model`` (a trained model as ``train`` returns it, or its file) for rbf-paper
    and rbf-success. Returns the experiment's id and rate."""
    if isinstance(model, dict):
        text = json.dumps(model)
    elif model is not None:
        with open(model, encoding="utf-8") as file:
            text = file.read()
    else:
        text = None
    return json.loads(_hymas.evaluate_json(os.fspath(db), policy, text, seed, trials))
