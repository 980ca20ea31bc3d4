"""hymas/VSSMA-v0: rSoccer's three-robot environment against hymas's simple team."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hymas


def test_gymnasiums_env_checker_passes_and_rewards_are_rsoccers_per_robot():
    env = gym.make("hymas/VSSMA-v0")
    check_env(env.unwrapped)
    observations, _ = env.reset(seed=1)
    assert observations.shape == (3, 40)
    # Robot 1 sees itself first, then robot 0 (as robot 0 sees itself).
    assert np.array_equal(observations[1][11:18], observations[0][4:11])
    for _ in range(1200):
        observations, reward, terminated, truncated, info = env.step(np.full((3, 2), 0.8, dtype=np.float32))
        assert info["rewards"].shape == (3,) and reward == pytest.approx(info["rewards"].sum())
        if terminated or truncated:
            break
    assert terminated or truncated
    with pytest.raises(ValueError, match=r"robot 2's action 0 is NaN"):
        env.reset(seed=2)
        env.step(np.array([[0, 0], [0, 0], [np.nan, 0]], dtype=np.float64))


def test_a_frame_shows_the_match_from_above():
    env = gym.make("hymas/VSSMA-v0", render_mode="rgb_array")
    env.reset(seed=4)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    # The field's green and both teams' colours are drawn.
    colours = {tuple(c) for c in frame.reshape(-1, 3)[::7]}
    assert len(colours) > 4
    assert hymas.VSSMAEnv().render() is None
