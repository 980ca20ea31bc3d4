"""hymas for Python: Gymnasium environments on hymas's robot-soccer simulator.

Importing ``hymas`` registers the environments with Gymnasium:

- ``hymas/VSS-v0``: rSoccer's VSS-v0 (3 a side, blue robot 0 the agent, the others on
  Ornstein-Uhlenbeck noise) on hymas's rapier2d world; see ``hymas.envs.VSSEnv``.
- ``hymas/VSSMA-v0``: rSoccer's VSSMA-v0, the three blue robots against hymas's simple
  team; see ``hymas.envs.VSSMAEnv``.
- ``hymas/VSSGk-v0``: rSoccer's VSSGk-v0, a goalkeeper against hymas's attacker; see
  ``hymas.envs.VSSGkEnv``.
- ``hymas/Shoot-v0``: the paper's shooting experiment, one trial an episode; see
  ``hymas.envs.ShootEnv``.
- ``hymas/Match-v0``: a full match with the blue team the agent's, against hymas or the
  simple team; see ``hymas.envs.MatchEnv``.

``hymas.vector.make`` steps many VSS-v0 worlds in Rust threads; ``hymas.match`` plays a
match, one side of which may be a Python team.
"""

from gymnasium.envs.registration import register

from hymas import rbf, replay, roles, shoot, vector
from hymas._hymas import HymasError
from hymas.envs import MatchEnv, ShootEnv, VSSEnv, VSSGkEnv, VSSMAEnv
from hymas.matches import match, series

__all__ = [
    "HymasError",
    "MatchEnv",
    "ShootEnv",
    "VSSEnv",
    "VSSGkEnv",
    "VSSMAEnv",
    "match",
    "rbf",
    "replay",
    "roles",
    "series",
    "shoot",
    "vector",
]

# The 1200-step limit is the task's own (it truncates), as the vectorised environments
# need it in Rust; no TimeLimit wrapper is added on top.
register(id="hymas/VSS-v0", entry_point="hymas.envs:VSSEnv")
register(id="hymas/VSSMA-v0", entry_point="hymas.envs:VSSMAEnv")
register(id="hymas/VSSGk-v0", entry_point="hymas.envs:VSSGkEnv")
register(id="hymas/Shoot-v0", entry_point="hymas.envs:ShootEnv")
register(id="hymas/Match-v0", entry_point="hymas.envs:MatchEnv")
