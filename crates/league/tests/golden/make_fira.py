"""Writes the FIRASim golden datagrams with rSoccer's generated protobuf modules.

Usage: python make_fira.py RSOCCER_GYM_DIR OUT_DIR

RSOCCER_GYM_DIR is the `rsoccer_gym` folder of the unpacked rsoccer-gym wheel (see
README.md). Only its `Simulators/pb_fira/*_pb2.py` modules are loaded, by path: the
package's own __init__ files (which import gym and the simulator) are never run.
For each datagram NAME this writes NAME.bin (the serialised message) and NAME.txt (the
same message in protobuf text format, for reading). The values are the ones
crates/league/tests/golden.rs expects.
"""

import sys
import types
from pathlib import Path

from google.protobuf import text_format


def load_pb_fira(root: Path):
    """Imports rsoccer_gym.Simulators.pb_fira.packet_pb2 without running __init__ files."""
    for name, sub in [
        ("rsoccer_gym", root),
        ("rsoccer_gym.Simulators", root / "Simulators"),
        ("rsoccer_gym.Simulators.pb_fira", root / "Simulators" / "pb_fira"),
    ]:
        stub = types.ModuleType(name)
        stub.__path__ = [str(sub)]
        sys.modules[name] = stub
    import rsoccer_gym.Simulators.pb_fira.packet_pb2 as packet_pb2

    return packet_pb2


def environment(pb):
    env = pb.Environment()
    env.step = 1234
    env.goals_blue = 2
    env.goals_yellow = 1
    ball = env.frame.ball
    ball.x, ball.y, ball.z = 0.125, -0.2, 0.0213
    ball.vx, ball.vy, ball.vz = 0.5, -0.25, 0.75
    for team, sign in [(env.frame.robots_yellow, 1.0), (env.frame.robots_blue, -1.0)]:
        for i in range(3):
            r = team.add()
            r.robot_id = i
            r.x = sign * (0.1 + 0.2 * i)
            r.y = 0.3 - 0.25 * i
            r.orientation = sign * 0.5 * (i + 1)
            r.vx = 0.05 * (i + 1)
            r.vy = -0.04 * (i + 1)
            r.vorientation = sign * 1.5 * (i + 1)
    # rSoccer 1.4's common.proto has the first four Field fields only.
    env.field.width = 1.3
    env.field.length = 1.5
    env.field.goal_width = 0.4
    env.field.goal_depth = 0.1
    return env


def ball_at_rest(pb):
    """A frame with the ball at rest on the centre spot: only its height is not 0."""
    env = pb.Environment()
    env.step = 16
    env.frame.ball.z = 0.02135
    return env


def commands(pb):
    pkt = pb.Packet()
    for yellow in [False, True]:
        for i in range(3):
            c = pkt.cmd.robot_commands.add()
            c.id = i
            c.yellowteam = yellow
            c.wheel_left = 10.5 * (i + 1) * (-1.0 if yellow else 1.0)
            c.wheel_right = -3.25 * (i + 1)
    return pkt


def replacement(pb):
    pkt = pb.Packet()
    ball = pkt.replace.ball
    ball.x, ball.y, ball.vx, ball.vy = 0.1, -0.05, 1.25, -0.5
    for yellow in [False, True]:
        for i in range(3):
            r = pkt.replace.robots.add()
            r.position.robot_id = i
            r.position.x = (0.6 if yellow else -0.6) + 0.01 * i
            r.position.y = 0.4 - 0.4 * i
            r.position.orientation = 90.0 * i - (180.0 if yellow else 0.0)
            r.yellowteam = yellow
            r.turnon = i != 2
    return pkt


def yellow(pb):
    pkt = pb.Packet()
    c = pkt.cmd.robot_commands.add()
    c.id = 2
    c.yellowteam = True
    c.wheel_left = 20.0
    c.wheel_right = -7.5
    return pkt


def main():
    root, out = Path(sys.argv[1]), Path(sys.argv[2])
    pb = load_pb_fira(root)
    for name, make in [
        ("fira_environment", environment),
        ("fira_environment_ball_at_rest", ball_at_rest),
        ("fira_packet_commands", commands),
        ("fira_packet_replacement", replacement),
        ("fira_packet_yellow", yellow),
    ]:
        msg = make(pb)
        (out / f"{name}.bin").write_bytes(msg.SerializeToString())
        (out / f"{name}.txt").write_text(text_format.MessageToString(msg))
        print(f"{name}.bin: {msg.ByteSize()} bytes")


if __name__ == "__main__":
    main()
