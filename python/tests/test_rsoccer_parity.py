"""hymas/VSS-v0 against rSoccer's own code: trajectories recorded from hymas's environment,
replayed state by state through rSoccer 1.4's VSSEnv (in its own Python 3.10 venv, as
benches/rsoccer/run makes it; HYMAS_RSOCCER_PYTHON names its interpreter), give hymas's
observations and rewards."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import hymas

HERE = Path(__file__).parent


def rsoccer_python():
    python = os.environ.get("HYMAS_RSOCCER_PYTHON")
    if python:
        return python
    if os.environ.get("CI"):
        pytest.fail("HYMAS_RSOCCER_PYTHON is not set: the parity test needs rSoccer's venv")
    pytest.skip("HYMAS_RSOCCER_PYTHON is not set (rSoccer's venv, see benches/rsoccer)")


def record(seed, steps):
    """An episode under actions that saturate, fall in the dead zone and reverse."""
    env = hymas.VSSEnv()
    observation, _ = env.reset(seed=seed)
    start = listed(env.true_state())
    del start["sent"], start["noise"]
    episode = {"start": start, "steps": []}
    ours = {"observations": [observation], "rewards": [], "dones": []}
    rng = np.random.default_rng(seed)
    for k in range(steps):
        action = rng.uniform(-1.5, 1.5, size=2) if k % 3 else rng.uniform(-0.05, 0.05, size=2)
        observation, reward, terminated, truncated, _ = env.step(action)
        state = listed(env.true_state())
        state.pop("noise")
        episode["steps"].append({"state": state, "sent": state.pop("sent")})
        ours["observations"].append(observation)
        ours["rewards"].append(reward)
        ours["dones"].append(terminated)
        if terminated or truncated:
            break
    return episode, ours


def listed(state):
    return {key: value.tolist() for key, value in state.items()}


def test_observations_and_rewards_are_rsoccers_on_the_same_states(tmp_path):
    python = rsoccer_python()
    recorded, ours = zip(*(record(seed, 400) for seed in range(6)))
    assert any(any(o["dones"]) for o in ours), "no recorded episode ended with a goal"
    (tmp_path / "recorded.json").write_text(json.dumps(list(recorded)))
    subprocess.run(
        [python, str(HERE / "rsoccer_replay.py"), str(tmp_path / "recorded.json"), str(tmp_path / "theirs.json")],
        check=True,
        timeout=300,
    )
    theirs = json.loads((tmp_path / "theirs.json").read_text())
    # The same field and top speed as hymas's.
    assert theirs["field"] == [1.5, 1.3, 0.1, 0.15]
    assert abs(theirs["max_v"] - hymas._hymas.RSOCCER_MAX_V) < 1e-12
    for mine, rsoccer in zip(ours, theirs["episodes"]):
        np.testing.assert_allclose(
            np.array(mine["observations"]), np.array(rsoccer["observations"], dtype=np.float32), rtol=0, atol=1e-6
        )
        np.testing.assert_allclose(mine["rewards"], rsoccer["rewards"], rtol=1e-9, atol=1e-9)
        assert mine["dones"] == rsoccer["dones"]


def ks_statistic(a, b):
    """The two-sample Kolmogorov-Smirnov statistic: the largest gap between the samples'
    empirical distribution functions."""
    a, b = np.sort(a), np.sort(b)
    points = np.concatenate([a, b])
    gap = np.searchsorted(a, points, side="right") / len(a) - np.searchsorted(b, points, side="right") / len(b)
    return np.abs(gap).max()


def ks_critical(n, m, alpha=1e-6):
    """The statistic's critical value at `alpha` for samples of n and m (asymptotic). A
    dozen statistics are checked at every run, on rSoccer's unseeded draws: at 1e-6 each, a
    false alarm is about one run in 100,000."""
    return np.sqrt(-0.5 * np.log(alpha / 2)) * np.sqrt((n + m) / (n * m))


def same_spread(a, b, errors=5.0):
    """Whether the standard deviations of `a` and `b` agree within `errors` standard
    errors (a standard deviation's relative error is about 1 / sqrt(2 n))."""
    error = np.hypot(a.std() / np.sqrt(2 * len(a)), b.std() / np.sqrt(2 * len(b)))
    return abs(a.std() - b.std()) < errors * error


def nearest(points):
    points = np.asarray(points)
    gaps = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=-1)
    gaps[np.diag_indices(len(points))] = np.inf
    return gaps.min()


def test_random_starts_and_the_noise_follow_rsoccers_distributions(tmp_path):
    python = rsoccer_python()
    count = 3000
    subprocess.run(
        [python, str(HERE / "rsoccer_starts.py"), str(count), str(tmp_path / "theirs.json")],
        check=True,
        timeout=300,
    )
    theirs = json.loads((tmp_path / "theirs.json").read_text())
    env = hymas.VSSEnv()
    ours = []
    for seed in range(count):
        env.reset(seed=seed)
        state = env.true_state()
        robots = np.concatenate([state["blue"], state["yellow"]])[:, :3]
        ours.append({"ball": state["ball"][:2], "robots": robots})
    def columns(starts):
        ball = np.array([s["ball"] for s in starts])
        robots = np.array([s["robots"] for s in starts])
        headings = np.mod(robots[:, :, 2], 2 * np.pi).ravel()
        gaps = [nearest(np.vstack([s["ball"], np.asarray(s["robots"])[:, :2]])) for s in starts]
        return {
            "ball x": ball[:, 0],
            "ball y": ball[:, 1],
            "robot x": robots[:, :, 0].ravel(),
            "robot y": robots[:, :, 1].ravel(),
            "heading": headings,
            "nearest gap": np.array(gaps),
        }
    mine, rsoccer = columns(ours), columns(theirs["starts"])
    for name in mine:
        a, b = mine[name], rsoccer[name]
        d = ks_statistic(a, b)
        assert d < ks_critical(len(a), len(b)), f"{name}: KS {d:.4f}"
        # Uniform draws: the same support. Every column: the same spread, within five
        # standard errors.
        if name != "nearest gap":
            assert abs(a.min() - b.min()) < 0.01 and abs(a.max() - b.max()) < 0.01, name
        assert same_spread(a, b), f"{name}: std {a.std():.4f} against {b.std():.4f}"
    # The OU noise of one robot over whole episodes, at a few steps.
    their_noise = np.array(theirs["noise"])
    trajectories = []
    for seed in range(len(their_noise)):
        env.reset(seed=10_000 + seed)
        noise = []
        for _ in range(600):
            _, _, terminated, truncated, _ = env.step(np.zeros(2))
            noise.append(env.true_state()["noise"][0])
            if terminated or truncated:
                break
        trajectories.append(noise)
    for step in (0, 49, 599):
        mine = np.array([t[step] for t in trajectories if len(t) > step]).ravel()
        rsoccer = their_noise[:, step, :].ravel()
        d = ks_statistic(mine, rsoccer)
        assert d < ks_critical(len(mine), len(rsoccer)), f"noise at step {step + 1}: KS {d:.4f}"
        assert same_spread(mine, rsoccer), f"noise at step {step + 1}: std {mine.std():.4f} against {rsoccer.std():.4f}"
