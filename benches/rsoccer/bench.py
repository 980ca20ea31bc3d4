"""Real-time factor of Python FIRASim clients against `hymas sim serve --mode lockstep`:
this directory's pb2 client and rSoccer's `Fira` class, 3v3 (small field) and 5v5 (middle
field), each in ROUNDS fresh server processes; prints each run and the medians as JSON.

Usage: python bench.py HYMAS_BINARY [ROUNDS] [STEPS]
"""

import json
import os
import signal
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
VISION_PORT, COMMANDS_PORT = 31402, 31411


def one_run(hymas, client, team_size, steps):
    league = "small" if team_size == 3 else "middle"
    server = subprocess.Popen(
        [hymas, "sim", "serve", "--mode", "lockstep", "--referee", "off",
         "--league", league, "--team-size", str(team_size),
         "--vision", f"224.0.0.1:{VISION_PORT}", "--commands", f"127.0.0.1:{COMMANDS_PORT}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(0.5)
        out = subprocess.run(
            [sys.executable, os.path.join(HERE, "fira_rate.py"), str(VISION_PORT),
             str(COMMANDS_PORT), str(team_size), str(steps), client],
            check=True, capture_output=True, text=True)
        return json.loads(out.stdout)
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(timeout=10)


def main():
    hymas = sys.argv[1]
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    steps = int(sys.argv[3]) if len(sys.argv) > 3 else 6000
    medians = []
    for team_size in (3, 5):
        for client in ("pb2", "fira"):
            runs = [one_run(hymas, client, team_size, steps) for _ in range(rounds)]
            for run in runs:
                print(json.dumps(run), file=sys.stderr)
            medians.append({
                "client": client,
                "team_size": team_size,
                "rounds": rounds,
                "steps": steps,
                "real_time_factor": statistics.median(r["real_time_factor"] for r in runs),
                "round_trip_us_p50": statistics.median(r["round_trip_us"]["p50"] for r in runs),
                "round_trip_us_p99": statistics.median(r["round_trip_us"]["p99"] for r in runs),
            })
    print(json.dumps({"medians": medians}, indent=2))


if __name__ == "__main__":
    main()
