"""hymas.zoo: every robot of VSS-v0 an agent, under PettingZoo's own API test."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import hymas
from hymas import zoo


def test_pettingzoos_parallel_api_test_passes_and_frames_are_drawn():
    parallel_api_test(zoo.parallel_env(), num_cycles=1300)
    env = zoo.parallel_env(render_mode="rgb_array")
    env.reset(seed=2)
    assert env.render().shape == (616, 696, 3)


def test_a_seed_replays_every_agents_episode():
    def run(seed):
        env = zoo.parallel_env()
        observations, _ = env.reset(seed=seed)
        rows = [np.stack(list(observations.values()))]
        rng = np.random.default_rng(0)
        while env.agents:
            actions = {a: rng.uniform(-1, 1, 2) for a in env.agents}
            observations, rewards, *_ = env.step(actions)
            rows.append(np.stack(list(observations.values())))
            rows.append(np.array(list(rewards.values()))[:, None].repeat(40, axis=1))
            if len(rows) > 400:
                break
        return np.concatenate(rows)

    assert np.array_equal(run(5), run(5))
    assert not np.array_equal(run(5)[:6], run(6)[:6])


def test_a_missing_or_bad_action_is_refused_by_name():
    env = zoo.parallel_env()
    env.reset(seed=1)
    with pytest.raises(ValueError, match="no action for yellow_2"):
        env.step({a: np.zeros(2) for a in env.agents[:-1]})
    with pytest.raises(ValueError, match="agent blue_1's action 0 is NaN"):
        env.step({a: np.array([np.nan, 0.0]) if a == "blue_1" else np.zeros(2) for a in env.agents})
