"""A small FIRASim client in Python, built on the pb2 modules of rSoccer's PyPI package, that
drives `hymas sim serve --mode lockstep` as fast as the wire allows: every step it sends the
wheel commands of both teams in one Packet and waits for the frame. Prints one JSON line:
steps, wall seconds, steps per second, real-time factor (60 steps a simulated second) and
the round trip per step (p50, p99, microseconds).

With CLIENT `fira`, the loop is rSoccer's own `Fira` class instead (`send_commands`, then
`get_frame`, which parses each frame into rSoccer's `Frame`), as an rSoccer environment steps.

Usage: python fira_rate.py VISION_PORT COMMANDS_PORT TEAM_SIZE STEPS [pb2|fira]
"""

import json
import socket
import sys
import time
import warnings

warnings.filterwarnings("ignore")

import rsoccer_gym.Simulators.pb_fira.packet_pb2 as packet_pb2  # noqa: E402
from rsoccer_gym.Entities import Robot  # noqa: E402
from rsoccer_gym.Simulators.fira import Fira  # noqa: E402

STEPS_PER_SECOND = 60.0


def vision_socket(port):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind(("224.0.0.1", port))
    sock.settimeout(5.0)
    return sock


def commands(team_size, step):
    packet = packet_pb2.Packet()
    turn = 5.0 if (step // 120) % 2 == 0 else -5.0
    for yellow in (False, True):
        for robot_id in range(team_size):
            command = packet.cmd.robot_commands.add()
            command.id = robot_id
            command.yellowteam = yellow
            command.wheel_left = 20.0 + turn
            command.wheel_right = 20.0 - turn
    return packet.SerializeToString()


def pb2_loop(vision_port, commands_port, team_size, steps):
    """Round trips of `steps` steps with this file's own client; the last step (ms)."""
    vision = vision_socket(vision_port)
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    target = ("127.0.0.1", commands_port)
    last_step = -1
    trips = []
    for step in range(steps):
        sent = time.perf_counter()
        out.sendto(commands(team_size, step), target)
        # The server's idle frames (sent while it waits) are older steps: skip them.
        while True:
            data, _ = vision.recvfrom(1024)
            env = packet_pb2.Environment().FromString(data)
            if env.step > last_step:
                last_step = env.step
                break
        trips.append(time.perf_counter() - sent)
    return trips, last_step


def fira_loop(vision_port, commands_port, team_size, steps):
    """Round trips of `steps` steps with rSoccer's `Fira` class (it skips no idle frame)."""
    fira = Fira(vision_port=vision_port, cmd_port=commands_port)
    fira.vision_sock.settimeout(5.0)
    trips = []
    for step in range(steps):
        turn = 0.1 if (step // 120) % 2 == 0 else -0.1
        sent = time.perf_counter()
        fira.send_commands([
            Robot(yellow=yellow, id=i, v_wheel1=0.5 + turn, v_wheel2=0.5 - turn)
            for yellow in (False, True)
            for i in range(team_size)
        ])
        fira.get_frame()
        trips.append(time.perf_counter() - sent)
    return trips, None


def main():
    vision_port, commands_port = int(sys.argv[1]), int(sys.argv[2])
    team_size, steps = int(sys.argv[3]), int(sys.argv[4])
    client = sys.argv[5] if len(sys.argv) > 5 else "pb2"
    loop = {"pb2": pb2_loop, "fira": fira_loop}[client]
    started = time.perf_counter()
    trips, last_step = loop(vision_port, commands_port, team_size, steps)
    wall = time.perf_counter() - started
    trips.sort()
    rate = steps / wall
    print(json.dumps({
        "client": client,
        "team_size": team_size,
        "steps": steps,
        "wall_seconds": round(wall, 3),
        "steps_per_second": round(rate, 1),
        "real_time_factor": round(rate / STEPS_PER_SECOND, 1),
        "round_trip_us": {
            "p50": round(trips[len(trips) // 2] * 1e6),
            "p99": round(trips[int(len(trips) * 0.99)] * 1e6),
        },
        "last_step_ms": last_step,
    }))


if __name__ == "__main__":
    main()
