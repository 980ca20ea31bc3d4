"""Type stubs of the extension module ``hymas._hymas``."""

from typing import Any

import numpy as np
import numpy.typing as npt

OBSERVATIONS: int
MAX_STEPS: int
STEP_SECONDS: float
RSOCCER_MAX_V: float

class HymasError(Exception):
    """The base of every error hymas raises."""

class VssTask:
    """rSoccer's VSS-v0 on hymas's world; ``hymas.envs.VSSEnv`` wraps it."""

    def __init__(self, seed: int = 0) -> None: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]:
        """Starts an episode, from ``seed`` when given; returns the first observation."""
    def step(
        self, action: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Plays 25 ms: ``(observation, reward, terminated, truncated, info)``."""
    def state(self) -> dict[str, npt.NDArray[np.float64]]:
        """The world's true state: ``ball``, ``blue``, ``yellow`` and ``sent``."""
    @property
    def steps(self) -> int:
        """Steps played in this episode."""
