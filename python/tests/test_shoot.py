"""hymas/Shoot-v0: Gymnasium's checks, the experiment's own scenarios, and a learning check
small enough for CI: the cross-entropy method on a linear policy, no deep learning."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hymas

HELD_OUT = [(1, "evaluation", k) for k in range(300)]


def rate(env, policy, trials):
    goals = 0
    for trial in trials:
        observation, _ = env.reset(options={"trial": trial})
        _, reward, terminated, _, _ = env.step(np.array([policy(observation)]))
        assert terminated
        goals += reward
    return goals / len(trials)


def test_gymnasiums_env_checker_passes_and_an_episode_is_one_shot():
    env = gym.make("hymas/Shoot-v0")
    check_env(env.unwrapped)
    observation, info = env.reset(seed=3, options={"trial": (1, "evaluation", 7)})
    assert observation.shape == (14,) and info["trial"] == (1, "evaluation", 7)
    _, reward, terminated, truncated, info = env.step(np.array([0.0]))
    assert terminated and not truncated and reward in (0.0, 1.0)
    assert info["reason"] in {"goal", "intercepted_by_1", "intercepted_by_2", "missed", "stopped", "time_up"}
    with pytest.raises(hymas.HymasError, match="call reset"):
        env.step(np.array([0.0]))
    with pytest.raises(ValueError, match="unknown split|split"):
        env.reset(options={"trial": (1, "holdout", 0)})


def test_a_frame_shows_the_trial_at_step_1():
    env = gym.make("hymas/Shoot-v0", render_mode="rgb_array")
    env.reset(options={"trial": (1, "evaluation", 0)})
    frame = env.render()
    assert frame.shape == (816, 976, 3) and frame.dtype == np.uint8
    ball_x, ball_y = env.unwrapped._observation[:2]
    r, g, b = frame[int((1.02 - ball_y) * 400), int((ball_x + 1.22) * 400)]
    assert r > 200 and b < 60, (r, g, b)


def test_the_cross_entropy_method_on_a_linear_policy_learns_to_score_as_the_centre_rule():
    """From a policy aiming 0.4 rad off the goal's centre, which almost never scores, the
    cross-entropy method (20 linear policies over the standardised observation a round, the
    best 5 kept, 12 rounds, each scored on the same 100 collection trials) reaches the
    centre rule's rate. Everything is seeded: the result is the same at every run."""
    env = hymas.ShootEnv()
    training = [(11, "collection", k) for k in range(100)]
    observations = np.array([env.reset(options={"trial": t})[0] for t in training])
    centre, scale = observations.mean(axis=0), observations.std(axis=0) + 1e-9
    rng = np.random.default_rng(0)
    size = observations.shape[1] + 1
    mean = np.zeros(size)
    mean[-1] = 0.4
    spread = np.full(size, 0.03)
    spread[-1] = 0.2

    def policy(params):
        return lambda observation: float(params[:-1] @ ((observation - centre) / scale) + params[-1])

    start = rate(env, policy(mean), training)
    for _ in range(12):
        population = rng.normal(mean, spread, size=(20, size))
        scores = np.array([rate(env, policy(p), training) for p in population])
        elite = population[np.argsort(-scores, kind="stable")[:5]]
        mean, spread = elite.mean(axis=0), elite.std(axis=0) + 1e-3
    # Held out: run seed 2's first 300 evaluation scenarios (seeds 1 to 4 were looked at
    # while writing this; docs/python.md gives each).
    held_out = [(2, "evaluation", k) for k in range(300)]
    learned = rate(env, policy(mean), held_out)
    draws = np.random.default_rng(1)
    random_angles = rate(env, lambda o: draws.uniform(o[6], o[7]), held_out)
    print(f"start {start:.2f}, learned {learned:.3f}, random angles {random_angles:.3f}")
    assert start < 0.1
    assert learned >= 0.68, f"learned {learned:.3f} on the 300 held-out scenarios"
    assert learned > random_angles
