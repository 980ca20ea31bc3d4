"""hymas.vector: each environment plays as a single one seeded alike, on any number of
threads, with Gymnasium's NEXT_STEP autoreset."""

import gymnasium as gym
import numpy as np
import pytest

import hymas


def actions(t, n):
    k = np.arange(n)
    a = np.sin(0.31 * (7 * k + t))
    return np.stack([a, 1.0 - np.abs(a)], axis=1)


def run_vector(n, threads, steps, seed=40):
    env = hymas.vector.make("hymas/VSS-v0", num_envs=n, num_threads=threads)
    observations, infos = env.reset(seed=seed)
    assert observations.shape == (n, 40) and observations.dtype == np.float32
    assert env.observation_space.contains(observations)
    out = [(observations, None, None)]
    for t in range(steps):
        observations, rewards, terminations, truncations, infos = env.step(actions(t, n))
        out.append((observations, rewards, terminations | truncations))
    return out


def test_every_environment_plays_as_a_single_one_seeded_alike():
    n, steps = 3, 1300
    vector = run_vector(n, 2, steps)
    for k in range(n):
        env = gym.make("hymas/VSS-v0")
        observation, _ = env.reset(seed=40 + k)
        assert np.array_equal(vector[0][0][k], observation)
        ended = False
        for t in range(steps):
            if ended:
                observation, _ = env.reset()
                reward, done = 0.0, False
            else:
                observation, reward, terminated, truncated, _ = env.step(actions(t, n)[k])
                done = terminated or truncated
            assert np.array_equal(vector[t + 1][0][k], observation), (k, t)
            assert vector[t + 1][1][k] == reward and vector[t + 1][2][k] == done
            ended = done


def test_the_thread_count_changes_nothing():
    one, two = run_vector(4, 1, 200), run_vector(4, 2, 200)
    for (a, ra, da), (b, rb, db) in zip(one, two):
        assert np.array_equal(a, b)
        if ra is not None:
            assert np.array_equal(ra, rb) and np.array_equal(da, db)


def test_infos_and_errors():
    env = hymas.vector.make("hymas/VSS-v0", num_envs=2, num_threads=2)
    env.reset(seed=1)
    _, _, _, _, infos = env.step(np.zeros((2, 2)))
    assert infos["energy"].shape == (2,) and infos["_energy"].all()
    with pytest.raises(ValueError, match="environment 1's action 0 is NaN"):
        env.step(np.array([[0.0, 0.0], [np.nan, 0.0]]))
    with pytest.raises(ValueError, match=r"actions must be \(2, 2\)"):
        env.step(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="at least one thread"):
        hymas.vector.make("hymas/VSS-v0", num_envs=2, num_threads=0)
    with pytest.raises(ValueError, match="hymas/VSS-v0 only"):
        hymas.vector.make("CartPole-v1", num_envs=2)


def _in_child(queue, env):
    """In a forked child: step the parent's vector and play a series, both of whose thread
    pools the parent started before the fork."""
    observations, *_ = env.step(actions(0, env.num_envs))
    series = hymas.series(2, "simple", "simple", seed=3, minutes=0.1)
    queue.put((observations.tolist(), series["matches"]))


def test_a_forked_child_steps_its_parents_vector_and_plays_a_series():
    import multiprocessing

    env = hymas.vector.make("hymas/VSS-v0", num_envs=4, num_threads=2)
    env.reset(seed=8)
    twin = hymas.vector.make("hymas/VSS-v0", num_envs=4, num_threads=2)
    twin.reset(seed=8)
    hymas.series(2, "simple", "simple", seed=3, minutes=0.1)
    context = multiprocessing.get_context("fork")
    queue = context.Queue()
    child = context.Process(target=_in_child, args=(queue, env))
    child.start()
    # A pool inherited across the fork would leave the child waiting forever.
    child.join(timeout=60)
    if child.is_alive():
        child.kill()
        pytest.fail("the forked child hung on its parent's thread pools")
    assert child.exitcode == 0
    observations, matches = queue.get(timeout=5)
    expected, *_ = twin.step(actions(0, 4))
    assert np.array_equal(np.array(observations, dtype=np.float32), expected) and matches == 2
