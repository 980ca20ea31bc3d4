"""A Python team as a side of a hymas match, against the simple side and the paper's."""

import math

import pytest

import hymas


class ChaseTheBall:
    """Every robot drives at the ball: turn toward it, then go."""

    def __init__(self):
        self.cycles = 0

    def play(self, view):
        self.cycles += 1
        assert set(view) == {"time", "time_left", "score", "defends", "ball", "robots", "opponents"}
        if view["ball"] is None:
            return {}
        bx, by = view["ball"][:2]
        wheels = {}
        for number, x, y, theta, _, _ in view["robots"]:
            error = math.atan2(by - y, bx - x) - theta
            error = math.atan2(math.sin(error), math.cos(error))
            forward = 0.8 * max(0.0, math.cos(error))
            turn = 0.6 * error
            wheels[number] = (forward - turn, forward + turn)
        return wheels


def test_a_python_team_plays_a_whole_match_and_gets_the_same_report_from_the_same_seed():
    team = ChaseTheBall()
    report = hymas.match(blue=team, yellow="simple", seed=3, minutes=0.5)
    assert team.cycles == 30 * 60
    assert report["blue"]["team"] == "external" and report["yellow"]["team"] == "simple"
    assert report == hymas.match(blue=ChaseTheBall(), yellow="simple", seed=3, minutes=0.5)
    against_hymas = hymas.match(blue="hymas", yellow=ChaseTheBall(), seed=3, minutes=0.5)
    assert against_hymas["yellow"]["team"] == "external"


def test_an_exception_in_play_ends_the_match_and_is_raised_with_its_traceback():
    class Broken:
        def play(self, view):
            if view["time"] > 1.0:
                raise KeyError("my strategy broke")
            return {}

    with pytest.raises(KeyError, match="my strategy broke") as raised:
        hymas.match(blue=Broken(), yellow="simple", minutes=0.5)
    assert any(entry.name == "play" for entry in raised.traceback)


def test_bad_sides_and_bad_wheel_speeds_are_refused_by_name():
    class Wrong:
        def __init__(self, answer):
            self.answer = answer

        def play(self, view):
            return self.answer

    with pytest.raises(ValueError, match="dict from robot number"):
        hymas.match(blue=Wrong([1, 2]), minutes=0.1)
    with pytest.raises(ValueError, match="robot 9, which the side does not have"):
        hymas.match(blue=Wrong({9: (0.0, 0.0)}), minutes=0.1)
    with pytest.raises(ValueError, match=r"must be a tuple \(left, right\)"):
        hymas.match(blue=Wrong({0: 1.0}), minutes=0.1)
    with pytest.raises(ValueError, match="play\\(view\\) method"):
        hymas.match(blue=object())
    with pytest.raises(ValueError, match="play\\(view\\) method"):
        hymas.match(blue="external")
    with pytest.raises(ValueError, match="not both"):
        hymas.match(blue=ChaseTheBall(), yellow=ChaseTheBall())


def test_ctrl_c_interrupts_a_long_match_between_cycles():
    import subprocess
    import sys
    import time

    script = (
        "import os, signal, threading, hymas\n"
        "threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "hymas.match(minutes=600)\n"
    )
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode != 0 and "KeyboardInterrupt" in done.stderr, done.stderr
    # 600 simulated minutes take about 45 s here; the interrupt ends it within seconds.
    assert time.monotonic() - start < 10
