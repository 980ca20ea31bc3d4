#!/bin/bash
# Side by side with scipy.optimize.linear_sum_assignment: runs the `vs_scipy` example and
# its peer script scipy_lsa.py (next to this file) alternately ROUNDS times (default 11),
# single-threaded, on random uniform[0,1) n x n f64 matrices, and prints the median of each
# side's per-round medians (per-call microseconds), with the spread of the round medians.
#   crates/roles/benches/vs_scipy.sh        (PY=... SCIPY_BENCH=... ROUNDS=... to override)
# PY is a Python with scipy and numpy, by default the one that
#   python3 -m venv /tmp/peers/sci && /tmp/peers/sci/bin/pip install scipy numpy
# makes.
set -euo pipefail
ROOT=$(git rev-parse --show-toplevel)
ROUNDS=${ROUNDS:-11}
PY=${PY:-/tmp/peers/sci/bin/python}
SCIPY_BENCH=${SCIPY_BENCH:-$ROOT/crates/roles/benches/scipy_lsa.py}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
(cd "$ROOT" && cargo build --quiet --release -p hymas-roles --example vs_scipy)
BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/examples/vs_scipy
OUT=$(mktemp -d)
for round in $(seq 1 "$ROUNDS"); do
  "$BIN" > "$OUT/hymas.$round"
  "$PY" "$SCIPY_BENCH" > "$OUT/scipy.$round"
done
head -1 "$OUT/hymas.1"; head -1 "$OUT/scipy.1"
python3 - "$OUT" "$ROUNDS" <<'PY'
import statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
def medians(side):
    table = {}
    for r in range(1, rounds + 1):
        for line in open(f"{out}/{side}.{r}").read().split("\n")[2:]:
            if line:
                n, _, median, *_ = line.split(",")
                table.setdefault(int(n), []).append(float(median))
    return table
ours, theirs = medians("hymas"), medians("scipy")
print(f"{rounds} alternating rounds; per-call time, median of round medians [min-max of round medians]")
print(f"{'n':>5} {'hymas-roles':>32} {'scipy':>32} {'scipy/hymas':>12}")
for n in sorted(ours):
    a, b = ours[n], theirs[n]
    fmt = lambda v: f"{statistics.median(v):10.2f} us [{min(v):.2f}-{max(v):.2f}]"
    print(f"{n:>5} {fmt(a):>32} {fmt(b):>32} {statistics.median(b) / statistics.median(a):>11.2f}x")
PY
