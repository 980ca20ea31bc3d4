"""PPO from stable-baselines3 on hymas/VSS-v0, for those who have torch.

Not run in CI: torch from PyPI brings gigabytes of CUDA wheels. To run it:

    pip install ./python stable-baselines3
    python examples/python/ppo_vss.py --steps 200000

It trains blue robot 0 against the OU-noise robots with 8 environments, saves the policy
to ppo_vss.zip, then plays 10 evaluation episodes and prints their mean reward and goals.
"""

import argparse

import gymnasium as gym
import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env

import hymas  # noqa: F401  (registers hymas/VSS-v0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    envs = make_vec_env("hymas/VSS-v0", n_envs=args.envs, seed=args.seed)
    model = PPO("MlpPolicy", envs, seed=args.seed, verbose=1)
    model.learn(total_timesteps=args.steps)
    model.save("ppo_vss")
    env = gym.make("hymas/VSS-v0")
    rewards, goals = [], 0
    for episode in range(10):
        observation, _ = env.reset(seed=10_000 + episode)
        total, done = 0.0, False
        while not done:
            action, _ = model.predict(observation, deterministic=True)
            observation, reward, terminated, truncated, info = env.step(action)
            total += reward
            done = terminated or truncated
        rewards.append(total)
        goals += info["goals_blue"]
    print(f"mean reward {np.mean(rewards):.2f} over 10 episodes, {goals} blue goals")


if __name__ == "__main__":
    main()
