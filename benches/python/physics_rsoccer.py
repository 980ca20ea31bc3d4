"""Runs under rSoccer 1.4's Python: the physics measures of crates/gym/examples/physics.rs
on rc-robosim (rSoccer's VSS simulator, 25 ms steps), printed as JSON with the same keys.

Usage: physics_rsoccer.py
"""

import contextlib
import io
import json
import math

from rsoccer_gym.Entities import Ball, Frame, Robot
from rsoccer_gym.vss.env_vss import VSSEnv

with contextlib.redirect_stdout(io.StringIO()):
    ENV = VSSEnv()
SIM = ENV.rsim
DT = ENV.time_step
RADIUS = ENV.field.rbt_wheel_radius
MAX_V = ENV.max_v
PARKED = [(-0.55, 0.55), (0.0, 0.55), (0.55, 0.55), (-0.55, -0.55), (0.55, -0.55)]


def place(ball, velocity, robot):
    frame = Frame()
    frame.ball = Ball(x=ball[0], y=ball[1], v_x=velocity[0], v_y=velocity[1])
    x, y, theta = robot
    frame.robots_blue[0] = Robot(id=0, x=x, y=y, theta=theta)
    spots = iter(PARKED)
    for i in (1, 2):
        px, py = next(spots)
        frame.robots_blue[i] = Robot(id=i, x=px, y=py, theta=0.0)
    for i in range(3):
        px, py = next(spots)
        frame.robots_yellow[i] = Robot(id=i, x=px, y=py, theta=0.0)
    SIM.reset(frame)


def run(seconds, wheels, each):
    left, right = (w / RADIUS for w in wheels)
    for k in range(1, round(seconds / DT) + 1):
        commands = [Robot(yellow=False, id=0, v_wheel0=left, v_wheel1=right)]
        commands += [Robot(yellow=False, id=i, v_wheel0=0, v_wheel1=0) for i in (1, 2)]
        commands += [Robot(yellow=True, id=i, v_wheel0=0, v_wheel1=0) for i in range(3)]
        SIM.send_commands(commands)
        each(k * DT, SIM.get_frame())


def main():
    out = {}
    stopped = []

    def rolling(t, f):
        v = math.hypot(f.ball.v_x, f.ball.v_y)
        if abs(t - 0.5) < 1e-9:
            out["ball speed after 0.5 s (m/s)"] = v
        if abs(t - 1.0) < 1e-9:
            out["ball speed after 1 s (m/s)"] = v
            out["ball travel in 1 s (m)"] = f.ball.x + 0.5
        if t >= 0.2 and v < 0.01 and not stopped:
            stopped.append((t, f.ball.x + 0.5))

    place((-0.5, 0.3), (1.0, 0.0), (0.6, -0.3, 0.0))
    run(5.0, (0.0, 0.0), rolling)
    out["ball stops after (s)"], out["ball stops after (m)"] = stopped[0] if stopped else (None, None)

    def start(t, f):
        r = f.robots_blue[0]
        for at, name in ((0.1, "robot speed after 0.1 s (m/s)"), (0.25, "robot speed after 0.25 s (m/s)"), (1.0, "robot speed after 1 s (m/s)")):
            if abs(t - at) < 1e-9:
                out[name] = math.hypot(r.v_x, r.v_y)
        if abs(t - 1.0) < 1e-9:
            out["robot travel in 1 s (m)"] = r.x + 0.5

    place((0.6, 0.3), (0.0, 0.0), (-0.5, -0.2, 0.0))
    run(1.0, (MAX_V, MAX_V), start)

    def spin(t, f):
        if abs(t - 0.5) < 1e-9:
            out["turn rate after 0.5 s (deg/s)"] = f.robots_blue[0].v_theta

    place((0.6, 0.3), (0.0, 0.0), (0.0, 0.0, 0.0))
    run(0.5, (-MAX_V, MAX_V), spin)
    fastest = [0.0]

    def kick(t, f):
        fastest[0] = max(fastest[0], math.hypot(f.ball.v_x, f.ball.v_y))

    place((0.0, 0.0), (0.0, 0.0), (-0.3, 0.0, 0.0))
    run(1.0, (MAX_V, MAX_V), kick)
    out["ball's top speed when driven into (m/s)"] = fastest[0]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
