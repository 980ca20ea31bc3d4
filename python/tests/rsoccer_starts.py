"""Runs under rSoccer 1.4's own Python: draws VSSEnv's random starts and OU noise (from its
unseeded generators) and writes them for their distributions to be compared with hymas's.

Usage: rsoccer_starts.py COUNT OUT.json
"""

import contextlib
import io
import json
import math
import sys

import numpy as np
from rsoccer_gym.vss.env_vss import VSSEnv


def main():
    count = int(sys.argv[1])
    with contextlib.redirect_stdout(io.StringIO()):
        env = VSSEnv()
    starts = []
    for _ in range(count):
        f = env._get_initial_positions_frame()
        robots = [f.robots_blue[i] for i in range(3)] + [f.robots_yellow[i] for i in range(3)]
        starts.append(
            {
                "ball": [f.ball.x, f.ball.y],
                "robots": [[r.x, r.y, math.radians(r.theta)] for r in robots],
            }
        )
    # One robot's noise over the first 600 steps of an episode, a fifth as many times.
    ou = env.ou_actions[1]
    noise = []
    for _ in range(count // 5):
        ou.reset()
        noise.append([ou.sample().tolist() for _ in range(600)])
    json.dump({"starts": starts, "noise": noise}, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
