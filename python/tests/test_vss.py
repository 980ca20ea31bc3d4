"""hymas/VSS-v0 under Gymnasium's own checks, seeded, and refusing bad input by name."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hymas


def trajectory(env, seed, steps=150):
    observation, _ = env.reset(seed=seed)
    rows = [observation]
    rewards = []
    for k in range(steps):
        a = np.sin(0.37 * k)
        observation, reward, terminated, truncated, _ = env.step(
            np.array([a, 1.0 - a], dtype=np.float32)
        )
        rows.append(observation)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(rows), np.array(rewards)


def test_gymnasiums_env_checker_passes():
    env = gym.make("hymas/VSS-v0")
    check_env(env.unwrapped)
    assert env.observation_space.shape == (40,)
    assert env.action_space.shape == (2,)


def test_a_seed_replays_its_episode_exactly_and_another_does_not():
    env = gym.make("hymas/VSS-v0")
    first = trajectory(env, 7)
    again = trajectory(gym.make("hymas/VSS-v0"), 7)
    other = trajectory(env, 8)
    assert np.array_equal(first[0], again[0]) and np.array_equal(first[1], again[1])
    assert not np.array_equal(first[0][0], other[0][0])


def test_observations_stay_in_the_space_over_an_episode():
    env = gym.make("hymas/VSS-v0")
    observation, info = env.reset(seed=3)
    assert info == {}
    assert env.observation_space.contains(observation)
    for _ in range(300):
        observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(observation)
        assert isinstance(reward, float)
        assert set(info) == {"goal_score", "move", "ball_grad", "energy", "goals_blue", "goals_yellow"}
        if terminated or truncated:
            break


def test_bad_actions_and_a_step_after_the_end_raise_hymas_errors():
    env = hymas.VSSEnv()
    with pytest.raises(hymas.HymasError, match="call reset"):
        env.step(np.zeros(2))
    env.reset(seed=1)
    with pytest.raises(ValueError, match="action 0 is NaN"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="2 wheel speeds; this one has 3"):
        env.step(np.zeros(3))
    # Refused actions changed nothing: the episode goes on.
    env.step(np.zeros(2))


def test_an_episode_ends_by_a_goal_or_after_1200_steps():
    env = gym.make("hymas/VSS-v0")
    env.reset(seed=0)
    for step in range(1, 1201):
        _, reward, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
        if terminated:
            assert abs(reward) == 10.0
            break
        if truncated:
            assert step == 1200
            break
    else:
        pytest.fail("the episode neither ended nor was truncated in 1200 steps")
    with pytest.raises(hymas.HymasError, match="call reset"):
        env.step(np.zeros(2))


@pytest.mark.filterwarnings("ignore:.*render_mode")
def test_rgb_array_frames_show_the_ball_where_it_is_and_human_is_refused():
    env = gym.make("hymas/VSS-v0", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=4)
    frame = env.render()
    assert frame.shape == (616, 696, 3) and frame.dtype == np.uint8
    x, y = env.unwrapped.true_state()["ball"][:2]
    r, g, b = frame[int((0.77 - y) * 400), int((x + 0.87) * 400)]
    assert r > 200 and 80 < g < 160 and b < 60, (r, g, b)
    env.step(np.ones(2, dtype=np.float32))
    assert not np.array_equal(env.render(), frame)
    # gym.make turns "human" into Gymnasium's HumanRendering over rgb_array (a pygame
    # window where there is a display); the environment itself draws rgb_array only.
    human = gym.make("hymas/VSS-v0", render_mode="human")
    assert isinstance(human, gym.wrappers.HumanRendering)
    with pytest.raises(ValueError, match="renders rgb_array frames"):
        hymas.VSSEnv(render_mode="human")
