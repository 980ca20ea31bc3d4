"""Runs under rSoccer 1.4's own Python (its 3.10 venv): replays states recorded from
hymas/VSS-v0 through rSoccer's VSSEnv, carrying its state as its step() does (the last
frame, the ball potential, the commands sent), and writes its observations and rewards.

Usage: rsoccer_replay.py RECORDED.json OUT.json
"""

import contextlib
import io
import json
import math
import sys

from rsoccer_gym.Entities import Ball, Frame, Robot
from rsoccer_gym.vss.env_vss import VSSEnv


def frame(state):
    f = Frame()
    x, y, vx, vy = state["ball"]
    f.ball = Ball(x=x, y=y, v_x=vx, v_y=vy)
    for team, robots in (("blue", f.robots_blue), ("yellow", f.robots_yellow)):
        for i, (rx, ry, theta, rvx, rvy, omega) in enumerate(state[team]):
            robots[i] = Robot(
                id=i,
                yellow=team == "yellow",
                x=rx,
                y=ry,
                theta=math.degrees(theta),
                v_x=rvx,
                v_y=rvy,
                v_theta=math.degrees(omega),
            )
    return f


def main():
    recorded = json.load(open(sys.argv[1]))
    with contextlib.redirect_stdout(io.StringIO()):
        env = VSSEnv()
    field = env.field
    out = {
        "max_v": env.max_v,
        "field": [field.length, field.width, field.goal_depth, field.penalty_length],
        "episodes": [],
    }
    for episode in recorded:
        # As VSSEnv.reset: no last frame, no ball potential, no commands yet.
        env.reward_shaping_total = None
        env.previous_ball_potential = None
        env.last_frame = None
        env.sent_commands = None
        env.frame = frame(episode["start"])
        observations = [env._frame_to_observations().tolist()]
        rewards, dones = [], []
        for step in episode["steps"]:
            left, right = step["sent"]
            # rSoccer's commands are in rad/s of its wheels.
            radius = field.rbt_wheel_radius
            env.sent_commands = [Robot(yellow=False, id=0, v_wheel0=left / radius, v_wheel1=right / radius)]
            env.last_frame = env.frame
            env.frame = frame(step["state"])
            observations.append(env._frame_to_observations().tolist())
            reward, done = env._calculate_reward_and_done()
            rewards.append(float(reward))
            dones.append(bool(done))
        out["episodes"].append({"observations": observations, "rewards": rewards, "dones": dones})
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
