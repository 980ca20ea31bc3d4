"""PettingZoo environments: ``hymas.zoo.parallel_env()``, VSS-v0's world with every robot
of both teams an agent (``pip install "./python[zoo]"`` for PettingZoo)."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

try:
    from pettingzoo import ParallelEnv
except ImportError as missing:  # pragma: no cover - said once, at import
    raise ImportError('hymas.zoo needs PettingZoo: pip install "./python[zoo]"') from missing

import gymnasium as gym
from gymnasium.utils import seeding

from hymas import _hymas

__all__ = ["VSSParallelEnv", "parallel_env"]

AGENTS = [f"{team}_{k}" for team in ("blue", "yellow") for k in range(3)]


def parallel_env(render_mode: str | None = None) -> "VSSParallelEnv":
    """The six robots of VSS-v0 as a PettingZoo ``ParallelEnv``."""
    return VSSParallelEnv(render_mode=render_mode)


class VSSParallelEnv(ParallelEnv):
    """VSS-v0's world, 3 a side, with all six robots agents: ``blue_0`` .. ``yellow_2``.

    Each agent observes what rSoccer's multi-agent VSS environment shows a robot, 40 values
    normalised as VSS-v0's: the ball, itself, its two teammates (x, y, sin θ, cos θ, vx, vy,
    ω), then the three opponents (x, y, vx, vy, ω); yellow's agents see the field turned
    half a turn, so every agent attacks towards +x. Its action is its two wheel speeds as
    fractions of rSoccer's 1.198 m/s. A goal pays 10 to the scoring team's agents and
    charges 10 to the others, and ends the episode for all; otherwise each agent gets its
    team's ball-potential gradient (0.8) plus its own move-to-ball (0.2) and energy (2e-4)
    terms. Episodes are truncated after 1200 steps of 25 ms.
    """

    metadata = {"name": "hymas_vss_v0", "render_modes": ["rgb_array"], "is_parallelizable": True}

    def __init__(self, render_mode: str | None = None) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: hymas.zoo renders rgb_array frames")
        self.render_mode = render_mode
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self._players = _hymas.VssPlayers()
        self._np_random = None
        self._started = False

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> gym.spaces.Box:
        bound = np.float32(1.2)
        return gym.spaces.Box(-bound, bound, shape=(_hymas.OBSERVATIONS,), dtype=np.float32)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> gym.spaces.Box:
        return gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        task_seed = None
        if seed is not None or not self._started:
            self._np_random, _ = seeding.np_random(seed)
            task_seed = int(self._np_random.integers(0, 2**63))
        self._started = True
        observations = self._players.reset(task_seed)
        self.agents = list(self.possible_agents)
        return dict(zip(self.agents, observations)), {a: {} for a in self.agents}

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the field from above, a uint8 RGB array."""
        if self.render_mode != "rgb_array":
            return None
        return self._players.render()

    def step(self, actions: dict[str, np.ndarray]):
        if not self.agents:
            raise _hymas.HymasError("the episode is over: call reset before step")
        missing = [a for a in self.possible_agents if a not in actions]
        if missing:
            raise ValueError(f"no action for {', '.join(missing)}: every agent acts every step")
        rows = np.array([np.asarray(actions[a], dtype=np.float64).reshape(2) for a in self.possible_agents])
        observations, rewards, terminated, truncated = self._players.step(rows)
        agents = self.possible_agents
        out = (
            dict(zip(agents, observations)),
            {a: float(r) for a, r in zip(agents, rewards)},
            {a: bool(terminated) for a in agents},
            {a: bool(truncated) for a in agents},
            {a: {} for a in agents},
        )
        if terminated or truncated:
            self.agents = []
        return out
