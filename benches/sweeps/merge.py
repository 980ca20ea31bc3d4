"""The cost of splitting a series: one part's start-up and file (a series of N single-match
parts of --minutes M played one after another, against the same series in one process on
one thread), and `hymas merge` of the N parts: its wall time and peak memory, median of
ROUNDS. The merged report is checked against the one-process series byte for byte.

Usage: python3 benches/sweeps/merge.py [--parts 1000] [--minutes 0.1] [--rounds 5]
       [--hymas target/release/hymas]
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path


def run(args, **kw):
    """Runs `args`; its wall time (s), peak memory (KB) and stdout."""
    start = time.perf_counter()
    child = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, **kw)
    out = child.stdout.read()
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"{args[:3]} failed ({status})")
    return wall, usage.ru_maxrss, out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--parts", type=int, default=1000)
    parser.add_argument("--minutes", default="0.1")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--hymas", default="target/release/hymas")
    a = parser.parse_args()
    hymas = str(Path(a.hymas).resolve())
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    series = [hymas, "match", "--series", str(a.parts), "--minutes", a.minutes]
    with tempfile.TemporaryDirectory() as folder:
        one_wall, _, one = run(series + ["--json"], env=env)
        start = time.perf_counter()
        for i in range(1, a.parts + 1):
            out = f"{folder}/p{i}.part.json"
            run(series + ["--part", f"{i}/{a.parts}", "--out", out], env=env)
        parts_wall = time.perf_counter() - start
        size = sum(p.stat().st_size for p in Path(folder).glob("*.part.json"))
        merges = [run([hymas, "merge", folder, "--json"]) for _ in range(a.rounds)]
        if any(out != one for _, _, out in merges):
            raise SystemExit("the merged report differs from the one-process series")
    wall = statistics.median(m[0] for m in merges)
    memory = statistics.median(m[1] for m in merges)
    print(f"a series of {a.parts} matches of {a.minutes} min, on one thread:")
    print(f"  in one process:          {one_wall:.2f} s")
    print(f"  as {a.parts} parts in turn:  {parts_wall:.2f} s, {(parts_wall - one_wall) / a.parts * 1000:.1f} ms a part more")
    print(f"  part files:              {size} bytes, {size // a.parts} a part")
    print(f"  hymas merge (median of {a.rounds}): {wall:.3f} s, {memory / 1024:.1f} MB peak; its JSON is the one process's")


if __name__ == "__main__":
    main()
