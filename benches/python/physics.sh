#!/usr/bin/env bash
# The physics of hymas/VSS-v0 (rapier2d) against rSoccer's VSS-v0 (rc-robosim, ODE), the
# same measures on both: a markdown table for docs/python.md.
# Usage: benches/python/physics.sh [RSOCCER_PYTHON]   (default target/rsoccer-venv/bin/python)
set -euo pipefail
cd "$(dirname "$0")/../.."
rsoccer="${1:-target/rsoccer-venv/bin/python}"
hymas=$(cargo run -q --release -p hymas-gym --example physics)
theirs=$("$rsoccer" benches/python/physics_rsoccer.py 2>/dev/null)
python3 - "$hymas" "$theirs" <<'PY'
import json, sys
ours, theirs = json.loads(sys.argv[1]), json.loads(sys.argv[2])
print("| measure | rSoccer (rc-robosim) | hymas (rapier2d) |")
print("|---|---|---|")
for key in theirs:
    a, b = theirs[key], ours.get(key)
    cell = lambda v: "-" if v is None else f"{v:.3f}"
    print(f"| {key} | {cell(a)} | {cell(b)} |")
PY
