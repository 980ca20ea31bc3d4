"""rSoccer's own FIRASim client (`rsoccer_gym.Simulators.fira.Fira`) against `hymas sim serve`.

Resets a scene with a replacement, drives a robot of each team, reads the frames, and pushes
the ball into the yellow goal with a blue robot. Prints one JSON line of what it saw and exits
non-zero, naming the check, if any check fails. The server should run in lockstep with the
referee off (as FIRASim under rSoccer): `hymas sim serve --mode lockstep --referee off`.

Usage: python fira_check.py VISION_PORT COMMANDS_PORT
"""

import json
import math
import sys
import warnings

warnings.filterwarnings("ignore")  # gym's notice that it is unmaintained

from rsoccer_gym.Entities import Ball, Frame, Robot  # noqa: E402
from rsoccer_gym.Simulators.fira import Fira  # noqa: E402
import rsoccer_gym.Simulators.pb_fira.packet_pb2 as packet_pb2  # noqa: E402


def check(ok, what):
    if not ok:
        print(f"fira_check: {what}", file=sys.stderr)
        sys.exit(1)


def robot(x, y, theta_deg):
    r = Robot()
    r.x, r.y, r.theta = x, y, theta_deg
    return r


def command(robot_id, yellow, left, right):
    # Fira.send_commands divides v_wheel1 and v_wheel2 (m/s) by its wheel radius.
    return Robot(yellow=yellow, id=robot_id, v_wheel1=left, v_wheel2=right)


def main():
    vision_port, commands_port = int(sys.argv[1]), int(sys.argv[2])
    fira = Fira(vision_port=vision_port, cmd_port=commands_port)
    fira.vision_sock.settimeout(5.0)

    first = fira.get_frame()
    check(len(first.robots_blue) == 3 and len(first.robots_yellow) == 3, "3 robots a side")

    # Fira.reset numbers the robots it places from 1 (robot_id = i + 1), so the scene's
    # first robot of each team is robot 1, its second robot 2; robot 0 keeps its place.
    scene = Frame()
    scene.ball = Ball(x=0.55, y=0.05)
    scene.robots_blue = {0: robot(0.42, 0.05, 0.0), 1: robot(-0.3, 0.3, 90.0)}
    scene.robots_yellow = {0: robot(-0.5, -0.4, 180.0), 1: robot(-0.2, -0.4, 45.0)}
    fira.reset(scene)
    placed = fira.get_frame()
    blue1 = placed.robots_blue[1]
    check(abs(blue1.x - 0.42) < 0.01 and abs(blue1.y - 0.05) < 0.01, f"blue 1 placed: {blue1.x}, {blue1.y}")
    check(abs(blue1.theta) < 1.0, f"blue 1 faces +x: {blue1.theta} deg")
    check(abs(placed.robots_yellow[2].theta - 45.0) < 1.0, "yellow 2 turned to 45 deg")
    check(abs(placed.ball.x - 0.55) < 0.01, f"ball placed: {placed.ball.x}")

    # Blue 1 drives straight at the ball; yellow 2 spins on the spot.
    ball_max_x = placed.ball.x
    yellow_start = placed.robots_yellow[2].theta
    steps = 0
    for steps in range(1, 601):
        fira.send_commands([command(1, False, 0.8, 0.8), command(2, True, -0.3, 0.3)])
        frame = fira.get_frame()
        ball_max_x = max(ball_max_x, frame.ball.x)
        if frame.ball.x > 0.75 + 0.02:
            break
    check(ball_max_x > 0.77, f"ball into the right-hand goal: its x reached {ball_max_x:.3f}")
    turned = abs(((frame.robots_yellow[2].theta - yellow_start) + 180) % 360 - 180)
    check(turned > 5.0, f"yellow 2 spun: {turned:.1f} deg")

    # One more step; the raw Environment carries the goal count.
    fira.send_commands([command(1, False, 0.0, 0.0)])
    data, _ = fira.vision_sock.recvfrom(1024)
    env = packet_pb2.Environment().FromString(data)
    check(env.goals_blue == 1 and env.goals_yellow == 0, f"goals {env.goals_blue}-{env.goals_yellow}")
    # rSoccer's Frame leaves the ball's height out; the raw message has it, as FIRASim's.
    check(env.frame.HasField("ball") and env.frame.ball.z > 0.0, f"the ball's height: {env.frame.ball.z}")
    report = {
        "steps_to_goal": steps,
        "ball_max_x": round(ball_max_x, 4),
        "yellow_turned_deg": round(turned, 1),
        "goals_blue": env.goals_blue,
        "goals_yellow": env.goals_yellow,
        "datagram_bytes": len(data),
        "ball_z": env.frame.ball.z,
    }
    print(json.dumps(report))


if __name__ == "__main__":
    main()
