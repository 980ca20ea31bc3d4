"""Runs under rSoccer 1.4's Python: steps per second of its VSS-v0 with random actions.

Usage: rsoccer_steps.py STEPS  (prints one number)
"""

import contextlib
import io
import sys
import time

import numpy as np
from rsoccer_gym.vss.env_vss import VSSEnv

steps = int(sys.argv[1])
# gym 0.26's gym.make wraps it in a TimeLimit that expects Gymnasium's five values, where
# rSoccer's step gives four: the environment itself, with its registration's 1200 steps.
with contextlib.redirect_stdout(io.StringIO()):
    env = VSSEnv()
env.reset()
rng = np.random.default_rng(0)
played = 0
start = time.perf_counter()
for _ in range(steps):
    _, _, done, _ = env.step(rng.uniform(-1, 1, size=2).astype(np.float32))
    played += 1
    if done or played == 1200:
        env.reset()
        played = 0
print(steps / (time.perf_counter() - start))
