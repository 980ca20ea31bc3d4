"""Type stubs of the extension module ``hymas._hymas``."""

from typing import Any

import numpy as np
import numpy.typing as npt

OBSERVATIONS: int
MAX_STEPS: int
STEP_SECONDS: float
RSOCCER_MAX_V: float
SHOOT_OBSERVATIONS: int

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
    def render(self) -> npt.NDArray[np.uint8]:
        """The world from above, ``(height, width, 3)`` RGB."""
    def play(self, count: int, action: tuple[float, float]) -> None:
        """Plays ``count`` steps with ``action`` in Rust (a new episode whenever one ends)."""
    def state(self) -> dict[str, npt.NDArray[np.float64]]:
        """The world's true state: ``ball``, ``blue``, ``yellow`` and ``sent``."""
    @property
    def steps(self) -> int:
        """Steps played in this episode."""

class VssBatch:
    """``num_envs`` VSS tasks stepped together on ``num_threads`` threads, with Gymnasium's
    ``NEXT_STEP`` autoreset; ``hymas.vector.VSSVectorEnv`` wraps it."""

    def __init__(self, num_envs: int, num_threads: int) -> None: ...
    def reset(self, seeds: list[int] | None = None) -> npt.NDArray[np.float32]:
        """Starts every episode; returns the ``(num_envs, 40)`` observations."""
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        dict[str, npt.NDArray[np.float64]],
    ]:
        """Steps every environment (or resets those that ended at the last step)."""
    @property
    def num_envs(self) -> int:
        """The number of environments."""

class ShootTask:
    """The paper's shooting experiment, a trial an episode; ``hymas.envs.ShootEnv`` wraps it."""

    def render(self) -> npt.NDArray[np.uint8] | None:
        """The last trial started, at Step 1, from above."""
    def __init__(self, seed: int = 0) -> None: ...
    def reset(
        self, seed: int | None = None, trial: tuple[int, str, int] | None = None
    ) -> npt.NDArray[np.float64]:
        """Starts an episode: ``trial`` (run seed, split, index) when given."""
    def step(self, angle: float) -> tuple[float, str, float]:
        """Shoots at ``angle``: ``(reward, reason, duration)``."""
    @property
    def trial(self) -> tuple[int, str, int] | None:
        """The trial under way."""

def match_json(
    blue: Any, yellow: Any, seed: int = 1, minutes: float = 5.0, league: str = "middle"
) -> str:
    """Plays a match; its report as ``hymas match --json`` prints it (see ``hymas.match``)."""

def series_reports_json(
    matches: int,
    blue: str = "hymas",
    yellow: str = "simple",
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
) -> list[str]:
    """Plays ``matches`` matches from ``seed``; each one's report, as ``hymas match --json``
    prints it: a part of a series."""

def grid_cells(grid: str, config: str = "") -> int:
    """How many cells a grid file's TOML makes over a configuration's TOML."""

def grid_rows_json(grid: str, first: int, count: int, config: str = "") -> list[str]:
    """Plays ``count`` cells of the grid from cell ``first``; each row as JSON."""

def grid_report_json(rows: list[str]) -> str:
    """The grid's report, as ``hymas sweep run --json`` prints it, from every row in order."""

def series_of_json(
    reports: list[str],
    blue: str,
    yellow: str,
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
) -> str:
    """The series report of matches played one by one with ``match_json`` from ``seed`` on;
    ``"external"`` names a Python side."""

def series_json(
    matches: int,
    blue: str = "hymas",
    yellow: str = "simple",
    seed: int = 1,
    minutes: float = 5.0,
    league: str = "middle",
) -> str:
    """Plays a series; its report as ``hymas match --series N --json`` prints it."""

def reproduce_json(db: str, seed: int = 1, eval_trials: int = 3000) -> str:
    """The shooting experiment; its report as ``hymas shoot reproduce --json`` prints it."""

class VssPlayers:
    """VSS-v0's world with all six robots agents; ``hymas.zoo`` wraps it."""

    def render(self) -> npt.NDArray[np.uint8]:
        """The world from above, ``(height, width, 3)`` RGB."""
    def __init__(self, seed: int = 0) -> None: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]:
        """Starts an episode; the ``(6, 40)`` observations, blue 0-2 then yellow 0-2."""
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float64], bool, bool]:
        """Plays 25 ms: ``(observations, rewards, terminated, truncated)``."""

class MatchTask:
    """A full match with blue the agent's; ``hymas.envs.MatchEnv`` wraps it."""

    def render(self) -> npt.NDArray[np.uint8] | None:
        """The match's world from above, or None before the first reset."""
    def __init__(
        self, opponent: str = "simple", league: str = "small", minutes: float = 5.0, control: str = "team"
    ) -> None: ...
    @property
    def team_size(self) -> int: ...
    @property
    def controlled(self) -> int: ...
    @property
    def observation_size(self) -> int: ...
    def reset(self, seed: int) -> npt.NDArray[np.float32]:
        """Starts a match from ``seed``; returns the first observation."""
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], float, bool, tuple[int, int]]:
        """One control cycle: ``(observation, reward, terminated, score)``."""

def roles_solve_json(problem: str) -> str:
    """Solves a role-assignment problem (JSON); the report as JSON."""

class RbfNetwork:
    """A trained Gaussian RBF network."""

    def predict(self, inputs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """The outputs for each row of ``inputs``."""
    def to_json(self) -> str:
        """The network as JSON (the file ``hymas rbf predict`` reads)."""
    @staticmethod
    def from_json(text: str) -> RbfNetwork:
        """A network from such a JSON text."""
    @property
    def n_inputs(self) -> int: ...
    @property
    def n_outputs(self) -> int: ...

def rbf_fit(
    inputs: npt.NDArray[np.float64],
    targets: npt.NDArray[np.float64],
    centres: int = 20,
    classify: bool = False,
    ridge: float = 1e-6,
    seed: int = 1,
) -> RbfNetwork:
    """Trains a network (see ``hymas.rbf.fit``)."""

def read_replay(path: str) -> dict[str, Any]:
    """A replay as columns (see ``hymas.replay.read``)."""

def collect_json(db: str, seed: int = 1, trials: int = 1000) -> str:
    """The data collection; its experiment id and rate as JSON."""

def train_json(db: str, policy: str = "rbf-success", experiment: int | None = None, seed: int = 1) -> str:
    """Trains a model on a collection experiment; the model, its training and the experiment id."""

def evaluate_json(db: str, policy: str, model: str | None = None, seed: int = 1, trials: int = 300) -> str:
    """Scores a policy; its experiment id and rate as JSON."""

class VssMulti:
    """rSoccer's VSSMA-v0 against hymas's simple team; ``hymas.envs.VSSMAEnv`` wraps it."""

    def __init__(self) -> None: ...
    def reset(self, seed: int) -> npt.NDArray[np.float32]:
        """Starts an episode; the ``(3, 40)`` observations."""
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float64], bool, bool]:
        """Plays 25 ms: ``(observations, rewards, terminated, truncated)``."""
    def render(self) -> npt.NDArray[np.uint8] | None:
        """The field from above, ``(height, width, 3)`` RGB; None before a reset."""

class VssKeeper:
    """rSoccer's VSSGk-v0 against hymas's attacker; ``hymas.envs.VSSGkEnv`` wraps it."""

    def __init__(self, seed: int = 0) -> None: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]:
        """Starts an episode (from ``seed`` when given); the first observation."""
    def step(
        self, action: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Plays 25 ms: ``(observation, reward, terminated, truncated, info)``."""
    def state(self) -> dict[str, npt.NDArray[np.float64]]:
        """The true state: ``ball``, ``blue``, ``yellow``."""
    def render(self) -> npt.NDArray[np.uint8]:
        """The field from above, ``(height, width, 3)`` RGB."""
