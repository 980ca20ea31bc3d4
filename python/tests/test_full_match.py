"""hymas/Match-v0: a whole match with blue the agent's."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hymas


def test_gymnasiums_env_checker_passes_and_a_match_runs_to_its_end():
    env = gym.make("hymas/Match-v0", opponent="hymas", minutes=0.5)
    check_env(env.unwrapped)
    observation, info = env.reset(seed=2)
    assert observation.shape == (5 + 11 * 3 + 3,) and info["score"] == (0, 0)
    total, steps = 0.0, 0
    while True:
        observation, reward, terminated, truncated, info = env.step(np.tile([0.9, 1.0], (3, 1)))
        total += reward
        steps += 1
        if terminated:
            break
    assert steps == 30 * 60 and not truncated
    assert total == info["score"][0] - info["score"][1]


def test_a_seed_replays_the_match_and_bad_settings_are_refused():
    def run(seed):
        env = hymas.MatchEnv(minutes=0.2)
        observation, _ = env.reset(seed=seed)
        rows = [observation]
        for _ in range(400):
            rows.append(env.step(np.full((3, 2), 0.7))[0])
        return np.array(rows)

    assert np.array_equal(run(4), run(4))
    assert not np.array_equal(run(4), run(5))
    with pytest.raises(ValueError, match="hymas or simple"):
        hymas.MatchEnv(opponent="external")
    with pytest.raises(ValueError):
        hymas.MatchEnv(league="tiny")
    with pytest.raises(ValueError, match="positive time"):
        hymas.MatchEnv(minutes=0.0)


def test_rgb_array_frames_of_the_middle_league_field():
    env = gym.make("hymas/Match-v0", league="middle", minutes=0.1, render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    # 2.20 x 1.80 m and 0.12 m round it, at 400 pixels a metre.
    assert frame.shape == (816, 976, 3) and frame.dtype == np.uint8
    assert env.observation_space.shape == (5 + 11 * 5 + 3,)


def test_one_robot_under_the_agent_and_hymas_playing_the_rest():
    env = gym.make("hymas/Match-v0", control="robot", minutes=0.2)
    check_env(env.unwrapped)
    assert env.action_space.shape == (1, 2)
    first, _ = env.reset(seed=3)
    for _ in range(300):
        observation, *_ = env.step(np.array([[1.0, 1.0]], dtype=np.float32))
    assert not np.array_equal(first[12:19], observation[12:19])
    with pytest.raises(ValueError, match="team.*robot"):
        hymas.MatchEnv(control="goalkeeper")
