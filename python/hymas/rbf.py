"""Gaussian RBF networks (the paper's decision network) on NumPy arrays."""

from __future__ import annotations

import numpy as np

from hymas import _hymas
from hymas._hymas import RbfNetwork

__all__ = ["RbfNetwork", "fit", "load"]


def fit(
    inputs: np.ndarray,
    targets: np.ndarray,
    *,
    centres: int = 20,
    classify: bool = False,
    ridge: float = 1e-6,
    seed: int = 1,
) -> RbfNetwork:
    """Trains a network on ``inputs`` (n x d) and ``targets`` (n x k, or n): a regression
    by the hybrid method (k-means centres, ridge least-squares weights), or, with
    ``classify``, logistic outputs for 0/1 targets. ``predict`` gives an (n x k) array;
    ``to_json`` the file ``hymas rbf predict`` reads."""
    x = np.ascontiguousarray(inputs, dtype=np.float64)
    y = np.ascontiguousarray(targets, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    if y.ndim == 1:
        y = y[:, None]
    return _hymas.rbf_fit(x, y, centres, classify, ridge, seed)


def load(path: str) -> RbfNetwork:
    """A network from a JSON file written by ``hymas rbf fit`` or ``to_json``."""
    with open(path, encoding="utf-8") as file:
        return RbfNetwork.from_json(file.read())
