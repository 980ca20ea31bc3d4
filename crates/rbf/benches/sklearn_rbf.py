#!/usr/bin/env python3
"""The scikit-learn side of the hymas-rbf comparison (docs/performance.md, "RBF networks").

The task: a 4-input, 2-output regression. Inputs are uniform in [-1, 1]^4; the outputs are
    y0 = sin(pi x0) cos(pi x1 / 2) + x2^2 / 2 - 0.3 x3
    y1 = tanh(2 x0 x2) + 0.2 x1
plus Gaussian noise of standard deviation 0.05 on each. Training rows come from numpy's
default generator seeded 1, the 10,000 test rows from one seeded 2 (inputs drawn first, then
the noise). The Rust side (`cargo bench -p hymas-rbf --bench fit_predict`) samples the same
function, and reads these very rows when `HYMAS_RBF_BENCH_DATA` names a folder written by
`--write-csv`.

For each model it measures: the median fit time over REPS fits (wall and CPU), the time per
row of predicting the 10,000 test rows in one batch (median of 3, wall and CPU), the median
time of a one-row `predict` call (200 calls), and the test RMSE over both outputs. It
prints one line per model: N, the model's name and those figures as JSON.

Usage:
    sklearn_rbf.py N REPS [MODELS]                  generated data, N training rows
    sklearn_rbf.py --write-csv DIR N                write DIR/train.csv (N rows), DIR/test.csv
    sklearn_rbf.py --csv TRAIN TEST NOUT REPS [MODELS]
                                                    read CSVs with a header row; the last
                                                    NOUT columns are the outputs
MODELS is a comma-separated subset of the names in `MODELS` below (default: all).

Install its dependencies once, in a virtual environment:

    python3 -m venv /tmp/peers/sci && /tmp/peers/sci/bin/pip install scikit-learn scipy numpy

Compare with one-thread Rust code under `OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1`.
"""

import json
import os
import statistics
import sys
import time
import warnings

import numpy as np
import scipy
import sklearn
from scipy.spatial.distance import pdist
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.cluster import KMeans
from sklearn.kernel_approximation import RBFSampler
from sklearn.linear_model import Ridge
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import make_pipeline

warnings.filterwarnings("ignore")

TEST_ROWS = 10_000


def generate(n, seed):
    """n rows of the task: inputs (n x 4) and noisy outputs (n x 2)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, size=(n, 4))
    y0 = np.sin(np.pi * x[:, 0]) * np.cos(0.5 * np.pi * x[:, 1]) + 0.5 * x[:, 2] ** 2 - 0.3 * x[:, 3]
    y1 = np.tanh(2.0 * x[:, 0] * x[:, 2]) + 0.2 * x[:, 1]
    y = np.column_stack([y0, y1]) + 0.05 * rng.standard_normal((n, 2))
    return x, y


class GaussianLayer(BaseEstimator, TransformerMixin):
    """A Gaussian hidden layer: k-means centres and one width for all, Haykin's rule
    d_max / sqrt(2M) times `width_scale` (d_max: the largest distance between centres)."""

    def __init__(self, centres=50, width_scale=1.0):
        self.centres = centres
        self.width_scale = width_scale

    def fit(self, x, y=None):
        self.centres_ = KMeans(self.centres, n_init=1, random_state=0).fit(x).cluster_centers_
        d_max = pdist(self.centres_).max()
        self.width_ = self.width_scale * d_max / np.sqrt(2.0 * self.centres)
        self.centre_norms_ = (self.centres_**2).sum(axis=1)
        return self

    def transform(self, x):
        d2 = (x**2).sum(axis=1)[:, None] - 2.0 * x @ self.centres_.T + self.centre_norms_[None, :]
        return np.exp(-np.maximum(d2, 0.0) / (2.0 * self.width_**2))


MODELS = {
    # The hybrid RBF network as scikit-learn builds it: k-means centres, ridge output layer.
    "kmeans50+ridge": lambda: make_pipeline(GaussianLayer(50), Ridge(alpha=1e-6)),
    "kmeans50+ridge_sigma_x4": lambda: make_pipeline(GaussianLayer(50, 4.0), Ridge(alpha=1e-6)),
    # Random Fourier features of a Gaussian kernel.
    "rbfsampler500+ridge": lambda: make_pipeline(
        RBFSampler(gamma=2.0, n_components=500, random_state=0), Ridge(alpha=1e-3)
    ),
    # A small neural network, for scale.
    "mlp64x64": lambda: MLPRegressor(
        hidden_layer_sizes=(64, 64), max_iter=300, early_stopping=True, random_state=0
    ),
}


def write_csv(path, x, y):
    names = [f"x{i}" for i in range(x.shape[1])] + [f"y{i}" for i in range(y.shape[1])]
    np.savetxt(path, np.column_stack([x, y]), delimiter=",", header=",".join(names), comments="", fmt="%.17g")


def read_csv(path, outputs):
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return table[:, :-outputs], table[:, -outputs:]


def measure(make, x, y, x_test, y_test, reps):
    fit_wall, fit_cpu = [], []
    for _ in range(reps):
        wall, cpu = time.perf_counter(), time.process_time()
        model = make().fit(x, y)
        fit_wall.append(time.perf_counter() - wall)
        fit_cpu.append(time.process_time() - cpu)
    rows = len(x_test)
    batch_wall, batch_cpu = [], []
    for _ in range(3):
        wall, cpu = time.perf_counter(), time.process_time()
        predicted = model.predict(x_test)
        batch_wall.append((time.perf_counter() - wall) / rows)
        batch_cpu.append((time.process_time() - cpu) / rows)
    one_row = []
    for _ in range(200):
        wall = time.perf_counter()
        model.predict(x_test[:1])
        one_row.append(time.perf_counter() - wall)
    return {
        "fit_s_median": statistics.median(fit_wall),
        "fit_cpu_s_median": statistics.median(fit_cpu),
        "fit_s_all": [round(t, 4) for t in fit_wall],
        "batch_pred_us_per_sample": 1e6 * statistics.median(batch_wall),
        "batch_pred_cpu_us_per_sample": 1e6 * statistics.median(batch_cpu),
        "single_row_pred_us": 1e6 * statistics.median(one_row),
        "test_rmse": float(np.sqrt(np.mean((predicted - y_test) ** 2))),
    }


def main(args):
    if args[0] == "--write-csv":
        folder, n = args[1], int(args[2])
        os.makedirs(folder, exist_ok=True)
        write_csv(os.path.join(folder, "train.csv"), *generate(n, 1))
        write_csv(os.path.join(folder, "test.csv"), *generate(TEST_ROWS, 2))
        return
    if args[0] == "--csv":
        outputs = int(args[3])
        x, y = read_csv(args[1], outputs)
        x_test, y_test = read_csv(args[2], outputs)
        reps, rest = int(args[4]), args[5:]
    else:
        x, y = generate(int(args[0]), 1)
        x_test, y_test = generate(TEST_ROWS, 2)
        reps, rest = int(args[1]), args[2:]
    chosen = rest[0].split(",") if rest else list(MODELS)
    unknown = [name for name in chosen if name not in MODELS]
    if unknown:
        sys.exit(f"unknown model {unknown[0]!r}; known: {', '.join(MODELS)}")
    print("numpy", np.__version__, "scipy", scipy.__version__, "scikit-learn", sklearn.__version__,
          "OMP_NUM_THREADS", os.environ.get("OMP_NUM_THREADS", "unset"), flush=True)
    n = len(x)
    for name in chosen:
        # The network is fitted once on large sets: it is slow and only its error matters.
        runs = 1 if name.startswith("mlp") and n > 10_000 else reps
        print(n, name, json.dumps(measure(MODELS[name], x, y, x_test, y_test, runs)), flush=True)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
