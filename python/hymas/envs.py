"""The Gymnasium environments, each around a task of the extension module."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from hymas import _hymas


class VSSEnv(gym.Env):
    """rSoccer's ``VSS-v0`` on hymas's world (Gymnasium 1.x API).

    Observation: ``Box(-1.2, 1.2, (40,), float32)``, rSoccer's: the ball's x, y, vx, vy;
    each blue robot's x, y, sin θ, cos θ, vx, vy, ω; each yellow robot's x, y, vx, vy, ω;
    positions over 0.9 m, speeds over 1.198 m/s, turn rates over 1.198 m/s on 0.04 m.

    Action: ``Box(-1, 1, (2,), float32)``, blue robot 0's left and right wheel speeds as
    fractions of rSoccer's 1.198 m/s, with its 0.05 m/s dead zone; hymas's robot clamps
    them to its own 1.2 m/s.

    Reward: 10 for a blue goal, -10 for a yellow one (either ends the episode); otherwise
    0.2 x moving to the ball + 0.8 x the ball potential's gradient + 2e-4 x the energy
    penalty, as rSoccer's. ``info`` holds the shaping totals under rSoccer's keys. An
    episode is truncated after 1200 steps of 25 ms (30 s).
    """

    metadata = {"render_modes": [], "render_fps": 40}

    def __init__(self, render_mode: str | None = None) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: hymas/VSS-v0 does not render yet")
        self.render_mode = render_mode
        bound = np.float32(1.2)
        self.observation_space = gym.spaces.Box(
            -bound, bound, shape=(_hymas.OBSERVATIONS,), dtype=np.float32
        )
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._task = _hymas.VssTask()
        self._started = False

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        # The task's randomness is seeded from Gymnasium's generator when a seed is given
        # (and on the first reset), and otherwise goes on where the last episode left it.
        task_seed = None
        if seed is not None or not self._started:
            task_seed = int(self.np_random.integers(0, 2**63))
        self._started = True
        return self._task.reset(task_seed), {}

    def true_state(self) -> dict[str, np.ndarray]:
        """The world's true state after the last reset or step: ``ball`` (x, y, vx, vy),
        ``blue`` and ``yellow`` (a row per robot in the observation's order: x, y, θ, vx,
        vy, ω in m, rad, m/s and rad/s), ``sent`` (blue robot 0's wheel speeds in the last
        step, m/s, after rSoccer's clipping and dead zone) and ``noise`` (the other robots'
        Ornstein-Uhlenbeck actions, a row each: blue 1, 2, yellow 0, 1, 2)."""
        return self._task.state()

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        wheels = np.asarray(action, dtype=np.float64).reshape(-1)
        return self._task.step(wheels)
