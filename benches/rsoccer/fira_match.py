"""A whole lockstep match against `hymas sim serve`, every frame decoded with rSoccer's
generated protobuf modules: each must carry a ball with its height (`z` > 0), as FIRASim's
do. Drives all six robots in slow circles and answers every frame until the match ends.
Prints one JSON line (frames, the lowest ball height, the last step) and exits non-zero,
naming the check, if one fails.

Usage: python fira_match.py VISION_PORT COMMANDS_PORT
"""

import json
import socket
import struct
import sys
import warnings

warnings.filterwarnings("ignore")  # gym's notice that it is unmaintained

import rsoccer_gym.Simulators.pb_fira.packet_pb2 as packet_pb2  # noqa: E402


def vision_socket(port):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind(("", port))
    group = struct.pack("4s4s", socket.inet_aton("224.0.0.1"), socket.inet_aton("127.0.0.1"))
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, group)
    sock.settimeout(2.0)
    return sock


def commands(step):
    packet = packet_pb2.Packet()
    turn = 2.0 if (step // 240) % 2 == 0 else -2.0
    for yellow in (False, True):
        for robot_id in range(3):
            command = packet.cmd.robot_commands.add()
            command.id = robot_id
            command.yellowteam = yellow
            command.wheel_left = 10.0 + turn
            command.wheel_right = 10.0 - turn
    return packet.SerializeToString()


def main():
    vision_port, commands_port = int(sys.argv[1]), int(sys.argv[2])
    vision = vision_socket(vision_port)
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    target = ("127.0.0.1", commands_port)
    frames, lowest, last_step, sent = 0, float("inf"), -1, 0
    while True:
        out.sendto(commands(sent), target)
        sent += 1
        try:
            while True:
                data, _ = vision.recvfrom(1024)
                env = packet_pb2.Environment().FromString(data)
                frames += 1
                if not env.frame.HasField("ball"):
                    print(f"fira_match: frame of step {env.step} has no ball", file=sys.stderr)
                    sys.exit(1)
                lowest = min(lowest, env.frame.ball.z)
                if env.step > last_step:
                    last_step = env.step
                    break
        except socket.timeout:
            break  # the match is over: the server sends no more frames
    if lowest <= 0.0:
        print(f"fira_match: a ball with height {lowest}", file=sys.stderr)
        sys.exit(1)
    print(json.dumps({"frames": frames, "min_ball_z": lowest, "last_step": last_step}))


if __name__ == "__main__":
    main()
