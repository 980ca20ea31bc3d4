"""Steps per second of VSS-v0: rSoccer's (rc-robosim) and hymas's, single and vectorised,
side by side in one run, rounds in turn, medians reported; and the binding's share of a
step (hymas's Python step against the same steps played in Rust alone).

Usage: python benches/python/vss_speed.py [--rounds 5] [--rsoccer PYTHON] [--json]
(PYTHON: rSoccer's Python 3.10, e.g. target/rsoccer-venv/bin/python; without it rSoccer is
left out.)
"""

import argparse
import json
import statistics
import subprocess
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import hymas

HERE = Path(__file__).parent


def single(steps):
    env = gym.make("hymas/VSS-v0")
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, size=(steps, 2)).astype(np.float32)
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def in_rust(steps):
    task = hymas._hymas.VssTask()
    task.reset(0)
    start = time.perf_counter()
    task.play(steps, (0.6, 0.4))
    return steps / (time.perf_counter() - start)


def vector(envs, threads, steps):
    env = hymas.vector.make("hymas/VSS-v0", num_envs=envs, num_threads=threads)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    batches = max(1, steps // envs)
    actions = rng.uniform(-1, 1, size=(batches, envs, 2))
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    return batches * envs / (time.perf_counter() - start)


def rsoccer(python, steps):
    out = subprocess.run([python, str(HERE / "rsoccer_steps.py"), str(steps)], check=True, capture_output=True, text=True)
    return float(out.stdout.split()[-1])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--rsoccer-steps", type=int, default=2000)
    parser.add_argument("--rsoccer")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    cases = {"hymas, 1 env (gym.make)": lambda: single(args.steps), "hymas, 1 env in Rust alone": lambda: in_rust(args.steps)}
    for envs in (1, 2, 8, 16):
        for threads in (1, 2):
            if threads <= envs:
                cases[f"hymas vector, {envs} envs, {threads} threads"] = lambda e=envs, t=threads: vector(e, t, args.steps)
    if args.rsoccer:
        cases["rSoccer, 1 env"] = lambda: rsoccer(args.rsoccer, args.rsoccer_steps)
    results = {name: [] for name in cases}
    for _ in range(args.rounds):
        for name, case in cases.items():
            results[name].append(case())
    medians = {name: statistics.median(values) for name, values in results.items()}
    if args.json:
        print(json.dumps({"rounds": args.rounds, "steps_per_second": medians, "all": results}, indent=2))
        return
    print(f"| case | steps/s (median of {args.rounds}) | range |")
    print("|---|---|---|")
    for name, values in results.items():
        print(f"| {name} | {medians[name]:.0f} | {min(values):.0f}-{max(values):.0f} |")
    binding = medians["hymas, 1 env in Rust alone"] / medians["hymas, 1 env (gym.make)"] - 1
    print(f"\nthe binding (gym.make's wrappers, conversion, observation, reward) adds {100 * binding:.1f}% to a step played in Rust")
    if "rSoccer, 1 env" in medians:
        print(f"hymas, 1 env, against rSoccer, 1 env: {medians['hymas, 1 env (gym.make)'] / medians['rSoccer, 1 env']:.0f}x")
    for envs in (8, 16):
        two = medians[f"hymas vector, {envs} envs, 2 threads"], medians[f"hymas vector, {envs} envs, 1 threads"]
        print(f"{envs} envs, 2 threads against 1: {two[0] / two[1]:.2f}x")


if __name__ == "__main__":
    main()
