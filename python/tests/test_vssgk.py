"""hymas/VSSGk-v0: rSoccer's goalkeeper environment against hymas's attacker, its rewards
checked against rSoccer's own code on the same states."""

import json
import subprocess
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hymas
from test_rsoccer_parity import listed, rsoccer_python

HERE = Path(__file__).parent


def follow(observation):
    """Face along the goal line and follow the ball's y within the mouth."""
    ball_y, my_y = observation[1] * 0.9, observation[5] * 0.9
    heading = np.arctan2(observation[6], observation[7])
    error, forward = (heading - np.pi / 2, 1.0) if heading >= 0 else (heading + np.pi / 2, -1.0)
    speed = np.clip(forward * 6.0 * (np.clip(ball_y, -0.2, 0.2) - my_y), -1, 1)
    turn = np.clip(2.0 * error, -1, 1)
    return np.array([speed + turn, speed - turn])


def record(seed, policy):
    env = hymas.VSSGkEnv()
    observation, _ = env.reset(seed=seed)
    episode = {"start": listed(env.true_state()), "states": []}
    ours = {"observations": [observation], "rewards": [], "dones": [], "infos": []}
    while True:
        observation, reward, terminated, truncated, info = env.step(policy(observation))
        episode["states"].append(listed(env.true_state()))
        ours["observations"].append(observation)
        ours["rewards"].append(reward)
        ours["dones"].append(terminated)
        ours["infos"].append(info)
        if terminated or truncated:
            return episode, ours


def test_gymnasiums_env_checker_passes_and_a_seed_replays_the_episode():
    env = gym.make("hymas/VSSGk-v0", render_mode="rgb_array")
    check_env(env.unwrapped)
    runs = []
    for _ in range(2):
        observation, _ = env.reset(seed=3)
        steps = [observation]
        while True:
            observation, reward, terminated, truncated, info = env.step(follow(observation))
            steps.append(np.append(observation, reward))
            if terminated or truncated:
                break
        runs.append(np.concatenate(steps))
    assert np.array_equal(runs[0], runs[1])
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    with pytest.raises(ValueError, match=r"action 1 is NaN"):
        env.reset(seed=1)
        env.step(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="hymas/VSSGk-v0 renders rgb_array"):
        hymas.VSSGkEnv(render_mode="ansi")


def test_rewards_and_ends_are_rsoccers_on_the_same_states(tmp_path):
    python = rsoccer_python()
    policies = [follow, lambda o: np.zeros(2), lambda o: np.ones(2)]
    runs = [record(seed, policies[seed % 3]) for seed in range(12)]
    recorded, ours = zip(*runs)
    # Every way an episode ends, and a defence, are among them.
    rewards = [o["rewards"][-1] for o in ours]
    assert -5.0 in rewards and -2.0 in rewards and any(r > 1.9 for r in rewards)
    assert any(o["infos"][-1]["defense"] > 0 for o in ours)
    (tmp_path / "recorded.json").write_text(json.dumps(list(recorded)))
    subprocess.run(
        [python, str(HERE / "rsoccer_gk_replay.py"), str(tmp_path / "recorded.json"), str(tmp_path / "theirs.json")],
        check=True,
        timeout=300,
        cwd=HERE,
    )
    theirs = json.loads((tmp_path / "theirs.json").read_text())["episodes"]
    for mine, rsoccer in zip(ours, theirs):
        np.testing.assert_allclose(
            np.array(mine["observations"]), np.array(rsoccer["observations"], dtype=np.float32), rtol=0, atol=1e-6
        )
        np.testing.assert_allclose(mine["rewards"], rsoccer["rewards"], rtol=1e-9, atol=1e-9)
        assert mine["dones"] == rsoccer["dones"]
        for info, total in zip(mine["infos"], rsoccer["totals"]):
            for key, value in total.items():
                assert info[key] == pytest.approx(value, rel=1e-9, abs=1e-9), key
