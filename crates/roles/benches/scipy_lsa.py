#!/usr/bin/env python3
"""The scipy side of `crates/roles/benches/vs_scipy.sh`.

Measures the time of one call of scipy.optimize.linear_sum_assignment on random n x n
float64 cost matrices with entries uniform in [0, 1), for n = 5, 11, 100 and 1000. For each
n it draws a pool of at most 200 matrices from numpy's default generator seeded 42, solves
three of them to warm up, then times CALLS calls, cycling through the pool. It prints the
versions, a CSV header and one row per n: the median, smallest and 90th-percentile time of
one call, in microseconds. The Rust side (`cargo run --release -p hymas-roles --example
vs_scipy`) follows the same protocol and prints the same format, so the two can run in
turns on one machine.

Install its dependencies once, in a virtual environment:

    python3 -m venv /tmp/peers/sci && /tmp/peers/sci/bin/pip install scipy numpy

Run alone with `OMP_NUM_THREADS=1 /tmp/peers/sci/bin/python crates/roles/benches/scipy_lsa.py`.
"""

import statistics
import time

import numpy as np
import scipy
from scipy.optimize import linear_sum_assignment

# (n, calls timed); the Rust example uses the same pairs.
SIZES = [(5, 20000), (11, 20000), (100, 500), (1000, 10)]
POOL = 200
WARM_UP = 3


def time_calls(n, calls, rng):
    """Per-call times in microseconds, sorted."""
    pool = [rng.random((n, n)) for _ in range(min(calls, POOL))]
    for matrix in pool[:WARM_UP]:
        linear_sum_assignment(matrix)
    times = []
    for call in range(calls):
        matrix = pool[call % len(pool)]
        start = time.perf_counter_ns()
        linear_sum_assignment(matrix)
        times.append((time.perf_counter_ns() - start) / 1e3)
    times.sort()
    return times


def main():
    rng = np.random.default_rng(42)
    print("scipy", scipy.__version__, "numpy", np.__version__)
    print("n,reps,median_us,min_us,p90_us")
    for n, calls in SIZES:
        times = time_calls(n, calls, rng)
        p90 = times[int(len(times) * 0.9)]
        print(f"{n},{calls},{statistics.median(times):.2f},{times[0]:.2f},{p90:.2f}")


if __name__ == "__main__":
    main()
