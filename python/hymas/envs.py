"""The Gymnasium environments, each around a task of the extension module."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from hymas import _hymas


def _task_seed(env: gym.Env, seed: int | None) -> int | None:
    """The seed for an environment's task at a reset: drawn from Gymnasium's generator when
    a seed is given and on the first reset; None otherwise, so that the task's randomness
    goes on where the last episode left it."""
    if seed is None and getattr(env, "_started", False):
        return None
    env._started = True
    return int(env.np_random.integers(0, 2**63))


def _check_render_mode(env_id: str, render_mode: str | None) -> None:
    if render_mode not in (None, "rgb_array"):
        raise ValueError(
            f"render_mode {render_mode!r}: {env_id} renders rgb_array frames; "
            'gym.make(..., render_mode="human") shows them in a window (pygame)'
        )


class VSSEnv(gym.Env):
    """rSoccer's ``VSS-v0`` on hymas's world (Gymnasium 1.x API).

    Observation: ``Box(-1.2, 1.2, (40,), float32)``, rSoccer's: the ball's x, y, vx, vy;
    each blue robot's x, y, sin θ, cos θ, vx, vy, ω; each yellow robot's x, y, vx, vy, ω;
    positions over 0.9 m, speeds over 1.198 m/s, turn rates over 1.198 m/s on 0.04 m.

    Action: ``Box(-1, 1, (2,), float32)``, blue robot 0's left and right wheel speeds as
    fractions of rSoccer's 1.198 m/s, with its 0.05 m/s dead zone; hymas's robot clamps
    them to its own 1.2 m/s.

    Rendering: ``render_mode="rgb_array"`` gives the field from above, drawn in Rust;
    ``gym.make(..., render_mode="human")`` shows those frames in a window through
    Gymnasium's ``HumanRendering`` (pygame, where there is a display).

    Reward: 10 for a blue goal, -10 for a yellow one (either ends the episode); otherwise
    0.2 x moving to the ball + 0.8 x the ball potential's gradient + 2e-4 x the energy
    penalty, as rSoccer's. ``info`` holds the shaping totals under rSoccer's keys. An
    episode is truncated after 1200 steps of 25 ms (30 s).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}
    _id = "hymas/VSS-v0"
    _make_task = _hymas.VssTask

    def __init__(self, render_mode: str | None = None) -> None:
        _check_render_mode(self._id, render_mode)
        self.render_mode = render_mode
        bound = np.float32(1.2)
        self.observation_space = gym.spaces.Box(
            -bound, bound, shape=(_hymas.OBSERVATIONS,), dtype=np.float32
        )
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._task = type(self)._make_task()
        self._started = False

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        return self._task.reset(_task_seed(self, seed)), {}

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the field from above, a ``(616, 696, 3)``
        uint8 RGB array (400 pixels a metre)."""
        if self.render_mode != "rgb_array":
            return None
        return self._task.render()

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


class ShootEnv(gym.Env):
    """The paper's shooting experiment (Section 4.3) as an environment: an episode is one
    trial of hymas's protocol, a single decision.

    Observation: ``Box((14,), float64)``, what the attacker sees at Step 1: the
    ball (x, y, m), ``<d1, theta_d1, d2, theta_d2>`` (m, rad from the ball-to-goal
    direction), the goal mouth's two shot angles (rad, clockwise end first), each
    defender's x, y and heading (rad, in (-pi, pi]).

    Action: ``Box(-pi/2, pi/2, (1,), float64)``, the shot angle (rad from the ball-to-goal
    centre direction; the centre rule's is 0). An angle outside the mouth misses.

    Reward: 1 for a goal, else 0; every episode terminates after its step. ``info`` names
    why the trial ended (``reason``: goal, intercepted_by_1, intercepted_by_2, missed,
    stopped, time_up), its ``duration`` and its ``trial``.

    ``reset(options={"trial": (seed, split, index)})`` plays that trial of the experiment:
    ``(1, "evaluation", k)`` for k < 300 are the scenarios of the README's table. Without
    it, episodes are collection trials of run seeds drawn from the environment's seed.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 1}

    def __init__(self, render_mode: str | None = None) -> None:
        _check_render_mode("hymas/Shoot-v0", render_mode)
        self.render_mode = render_mode
        # The middle league's field with its goals (2.2 x 1.8 m), distances across it,
        # angles.
        pi = np.pi
        low = [-1.25, -0.95, 0.0, -pi, 0.0, -pi, -pi / 2, -pi / 2, -1.25, -0.95, -pi, -1.25, -0.95, -pi]
        high = [1.25, 0.95, 3.0, pi, 3.0, pi, pi / 2, pi / 2, 1.25, 0.95, pi, 1.25, 0.95, pi]
        self.observation_space = gym.spaces.Box(
            np.array(low), np.array(high), dtype=np.float64
        )
        self.action_space = gym.spaces.Box(-np.pi / 2, np.pi / 2, shape=(1,), dtype=np.float64)
        self._task = _hymas.ShootTask()
        self._started = False
        self._observation = np.zeros(_hymas.SHOOT_OBSERVATIONS)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        task_seed = _task_seed(self, seed)
        trial = (options or {}).get("trial")
        if trial is not None:
            seed_of_run, split, index = trial
            trial = (int(seed_of_run), str(split), int(index))
        self._observation = self._task.reset(task_seed, trial)
        return self._observation, {"trial": self._task.trial}

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the trial at Step 1, when the attacker chooses,
        from above (the middle league's field), a uint8 RGB array."""
        if self.render_mode != "rgb_array":
            return None
        return self._task.render()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        angle = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
        trial = self._task.trial
        reward, reason, duration = self._task.step(angle)
        info = {"reason": reason, "duration": duration, "trial": trial}
        return self._observation.copy(), reward, True, False, info


class MatchEnv(gym.Env):
    """A full hymas match with the blue team under the agent's control: the agent is blue's
    side in the match layer, so the referee's restarts (kick-offs after goals, half time),
    the camera's noise and the world model are the match's own. Yellow is ``"simple"`` or
    ``"hymas"`` (the paper's architecture).

    Observation: ``Box((5 + 11 n + 3,), float32)`` for n robots a side, blue's view
    filtered from the camera: the ball (x, y over the field's half length and half width,
    vx, vy over 2 m/s, seen), each blue robot by number (x, y, sin θ, cos θ, vx, vy over
    1.2 m/s, on), each opponent (x, y, sin θ, cos θ), then blue's goals, yellow's and the
    share of the match left.

    Action: ``Box(-1, 1, (n, 2), float32)``, each blue robot's left and right wheel speeds
    as fractions of its top speed; with ``control="robot"``, ``(1, 2)`` for blue robot 0
    alone, the paper's architecture (master, roles, agents) playing its teammates.

    Reward: +1 for a blue goal, -1 for a yellow one. A step is one control cycle (1/60 s);
    the episode is the whole match (``minutes``, 5 by default), then terminated.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 60}

    def __init__(
        self,
        opponent: str = "simple",
        league: str = "small",
        minutes: float = 5.0,
        control: str = "team",
        render_mode: str | None = None,
    ) -> None:
        _check_render_mode("hymas/Match-v0", render_mode)
        self.render_mode = render_mode
        self._task = _hymas.MatchTask(opponent, league, minutes, control)
        n = self._task.controlled
        size = self._task.observation_size
        low = np.full(size, -5.0, dtype=np.float32)
        high = np.full(size, 5.0, dtype=np.float32)
        low[-3:], high[-3:] = 0.0, (1000.0, 1000.0, 1.0)
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(n, 2), dtype=np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        observation = self._task.reset(int(self.np_random.integers(0, 2**63)))
        return observation, {"score": (0, 0)}

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the match's field from above (its true state),
        a uint8 RGB array."""
        if self.render_mode != "rgb_array":
            return None
        return self._task.render()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        rows = np.asarray(action, dtype=np.float64).reshape(-1, 2)
        observation, reward, terminated, score = self._task.step(rows)
        return observation, reward, terminated, False, {"score": score}


class VSSMAEnv(gym.Env):
    """rSoccer's ``VSSMA-v0`` (its ``VSSMAEnv``): the three blue robots as one agent's
    three robots, against hymas's simple team.

    Observation: ``Box(-1.2, 1.2, (3, 40), float32)``, one row a blue robot, as rSoccer's:
    the ball, the robot itself, its two teammates (x, y, sin θ, cos θ, vx, vy, ω), then the
    three opponents (x, y, vx, vy, ω), normalised as VSS-v0's.

    Action: ``Box(-1, 1, (3, 2), float32)``, each blue robot's wheel speeds as fractions of
    rSoccer's 1.198 m/s, with its dead zone.

    Reward: rSoccer's per robot (±10 each for a goal; otherwise 0.8 x the team's ball
    potential gradient + 0.2 x its own move-to-ball + 2e-4 x its own energy), in
    ``info["rewards"]``; Gymnasium's reward is a number, so the environment's is their sum.
    An episode ends at a goal or after 1200 steps of 25 ms.

    rSoccer's opponents there need torch models its package does not ship; here yellow is
    hymas's simple team (the attacker skill on the robot nearest the ball, the others on
    their kick-off spots), through the match layer with its camera and world model, and
    episodes start from the kick-off formation rather than rSoccer's random start.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}

    def __init__(self, render_mode: str | None = None) -> None:
        _check_render_mode("hymas/VSSMA-v0", render_mode)
        self.render_mode = render_mode
        bound = np.float32(1.2)
        self.observation_space = gym.spaces.Box(-bound, bound, shape=(3, _hymas.OBSERVATIONS), dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(3, 2), dtype=np.float32)
        self._task = _hymas.VssMulti()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        return self._task.reset(int(self.np_random.integers(0, 2**63))), {}

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the match's field from above (its true state),
        a uint8 RGB array."""
        if self.render_mode != "rgb_array":
            return None
        return self._task.render()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        rows = np.asarray(action, dtype=np.float64).reshape(3, 2)
        observations, rewards, terminated, truncated = self._task.step(rows)
        return observations, float(rewards.sum()), terminated, truncated, {"rewards": rewards}


class VSSGkEnv(VSSEnv):
    """rSoccer's ``VSSGk-v0`` (its ``rSimVSSGK``): blue robot 0 keeps the blue goal
    (x = -0.75) against an attacker.

    Observation and action: VSS-v0's (``Box(-1.2, 1.2, (40,))``, the keeper's two wheel
    speeds as fractions of 1.198 m/s). Each episode starts with the keeper at (-0.70, 0)
    facing +x, the ball and the other robots uniform 0.1 m from the walls (and, in hymas,
    0.1 m apart).

    Reward, as rSoccer's code computes it: -5 and the end when the keeper leaves x < -0.63,
    |y| < 0.4; -2 and the end for a goal; otherwise 0.3 x moving along y towards the ball's
    y (clipped to ±0.35) + 0.1 x (-0.6 - the keeper's x) + 1.8 x a defence (the ball came
    within 8 cm and its velocity's signs then changed, with rSoccer's formula) + 2 when the
    ball leaves the goal area (x < -0.6, |y| < 0.35) after entering it, which also ends the
    episode. ``info`` holds the totals under rSoccer's keys. 1200 steps of 25 ms at most.

    rSoccer's attacker is a torch model its package does not ship; here yellow robot 0 plays
    hymas's attacker skill (dribble at the goal, the geometric shot in range) on the true
    state. Blue robots 1 and 2 drive on Ornstein-Uhlenbeck noise; yellow 1 and 2 stand
    still, as they do in rSoccer (its commands for them are addressed to blue robots).
    """

    _id = "hymas/VSSGk-v0"
    _make_task = _hymas.VssKeeper

    def true_state(self) -> dict[str, np.ndarray]:
        """The world's true state after the last reset or step: ``ball`` (x, y, vx, vy),
        ``blue`` and ``yellow`` (a row per robot by number: x, y, θ, vx, vy, ω)."""
        return self._task.state()
