"""Vectorised environments: many worlds stepped in Rust threads with the GIL released.

``hymas.vector.make("hymas/VSS-v0", num_envs=8, num_threads=2)`` gives a
``gymnasium.vector.VectorEnv`` whose environment ``k``, reset with ``seed=s``, plays
exactly as ``gym.make("hymas/VSS-v0")`` reset with ``seed=s + k`` would, whatever the
number of threads.
"""

from __future__ import annotations

import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from hymas import _hymas
from hymas.envs import VSSEnv

__all__ = ["VSSVectorEnv", "make"]


def make(env_id: str, num_envs: int, num_threads: int | None = None) -> VectorEnv:
    """A vector of ``num_envs`` environments of ``env_id`` on ``num_threads`` threads (by
    default, as many as the machine has cores, at most one per environment)."""
    if env_id != "hymas/VSS-v0":
        raise ValueError(f"{env_id!r}: hymas.vector makes hymas/VSS-v0 only, so far")
    if num_threads is None:
        num_threads = max(1, min(num_envs, os.cpu_count() or 1))
    return VSSVectorEnv(num_envs, num_threads)


class VSSVectorEnv(VectorEnv):
    """``num_envs`` copies of ``hymas/VSS-v0`` (see ``hymas.envs.VSSEnv``) stepped together.

    Observations come as one ``(num_envs, 40)`` float32 array, new at every step, filled in
    Rust and handed to NumPy without a copy. Autoreset is Gymnasium's ``NEXT_STEP``: the step
    after an episode ends resets that environment, ignores its action and gives reward 0.
    ``infos`` holds rSoccer's shaping totals, an array each (with Gymnasium's ``_key``
    masks).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int, num_threads: int) -> None:
        self._batch = _hymas.VssBatch(num_envs, num_threads)
        self.num_envs = num_envs
        self.num_threads = num_threads
        single = VSSEnv()
        self.single_observation_space = single.observation_space
        self.single_action_space = single.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.render_mode = None
        self._started = False
        self._every = np.ones(num_envs, dtype=bool)
        self._every.setflags(write=False)

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        # Each environment's task is seeded as a single VSSEnv seeded alike would seed it.
        if seed is None and self._started:
            seeds = None
        else:
            if seed is None:
                base = [None] * self.num_envs
            elif isinstance(seed, int):
                base = [seed + k for k in range(self.num_envs)]
            else:
                base = list(seed)
            seeds = [int(seeding.np_random(s)[0].integers(0, 2**63)) for s in base]
        self._started = True
        return self._batch.reset(seeds), {}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        observations, rewards, terminations, truncations, shaping = self._batch.step(actions)
        # Every environment has every key: one read-only mask serves them all.
        infos: dict[str, Any] = dict(shaping)
        for key in shaping:
            infos[f"_{key}"] = self._every
        return observations, rewards, terminations, truncations, infos
