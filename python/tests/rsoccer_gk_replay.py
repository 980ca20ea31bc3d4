"""Runs under rSoccer 1.4's own Python (its 3.10 venv): replays states recorded from
hymas/VSSGk-v0 through rSoccer's rSimVSSGK, carrying its state as its step() does, and
writes its observations, rewards and ends.

rSoccer's wheel cannot import vss_gk.py as shipped: it imports torch and an attacker
module (`attacker/models.py`) that the package does not contain. Both are only used to
load the attacker's model in __init__, which the replay does not call; two empty modules
stand in for them so that the class's own code can be read and run.

Usage: rsoccer_gk_replay.py RECORDED.json OUT.json
"""

import contextlib
import io
import json
import sys
import types

from rsoccer_replay import frame

for name in ("torch", "rsoccer_gym.vss.env_gk.attacker", "rsoccer_gym.vss.env_gk.attacker.models"):
    sys.modules.setdefault(name, types.ModuleType(name))
sys.modules["rsoccer_gym.vss.env_gk.attacker.models"].DDPGActor = None
sys.modules["rsoccer_gym.vss.env_gk.attacker.models"].GaussianPolicy = None

from rsoccer_gym.vss.env_gk.vss_gk import rSimVSSGK  # noqa: E402
from rsoccer_gym.vss.vss_gym_base import VSSBaseEnv  # noqa: E402


def main():
    recorded = json.load(open(sys.argv[1]))
    env = rSimVSSGK.__new__(rSimVSSGK)
    with contextlib.redirect_stdout(io.StringIO()):
        # The base class's __init__ (the simulator, the field); rSimVSSGK's own would
        # load the attacker's model.
        VSSBaseEnv.__init__(env, field_type=0, n_robots_blue=3, n_robots_yellow=3, time_step=0.025)
    # rSoccer 1.4's class reads a `field_params` dict that nothing sets (an earlier
    # version's); the field's own values fill it.
    env.field_params = {
        "field_length": env.field.length,
        "field_width": env.field.width,
        "goal_depth": env.field.goal_depth,
    }
    out = {"episodes": []}
    for episode in recorded:
        # A fresh episode's memory, as hymas starts each one (rSoccer carries isInside and
        # ballInsideArea over from the last episode).
        env.reward_shaping_total = None
        env.previous_ball_direction = []
        env.isInside = False
        env.ballInsideArea = False
        env.frame = frame(episode["start"])
        observations = [env._frame_to_observations().tolist()]
        rewards, dones, totals = [], [], []
        for state in episode["states"]:
            env.last_frame = env.frame
            env.frame = frame(state)
            observations.append(env._frame_to_observations().tolist())
            reward, done = env._calculate_reward_and_done()
            rewards.append(float(reward))
            dones.append(bool(done))
            totals.append(dict(env.reward_shaping_total))
        out["episodes"].append({"observations": observations, "rewards": rewards, "dones": dones, "totals": totals})
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
