"""PPO (Stable-Baselines3) on the CLT town with a task, on mock servers: a few thousand steps, then
the trained policy's return next to the untrained one's.

    pip install -e '.[sb3]'        # on this project's machines first: pip install torch==2.13.0 (the CPU build)
    python examples/ppo_town.py [--timesteps 8192] [--envs 1] [--task cake] [--map low] [--trial-seed 0]

The task: reach where the task item lies (``clt_world/data/gym_town.yaml``: +5, +10, +20 on first coming within
32, 16 and 8 blocks of it, +100 at it, which ends the episode; 60 s of game time). The policy sees
FullStats (position, yaw...) and picks one of three commands per step: walk straight on, or walk
turning left or right; each step is 5 game ticks (0.25 s). Every episode is the same trial seed's
town (the same start, the same item's place), so a few thousand steps can show learning; drop
``--trial-seed`` for a new town each episode.
"""

from __future__ import annotations

import argparse
import logging
import sys
import time

import gymnasium as gym
import numpy as np

import harness.gym  # noqa: F401  (registers the ids)

ACTIONS = ["move 1\nturn 0", "move 1\nturn 0.5", "move 1\nturn -0.5"]
TICKS_PER_STEP = 5


class FixedTrial(gym.Wrapper):
    """Every episode on one trial seed's town."""

    def __init__(self, env: gym.Env, trial_seed: int):
        super().__init__(env)
        self.trial_seed = trial_seed

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=self.trial_seed, options=options)


def town(task: str, map_name: str, trial_seed: int | None) -> gym.Env:
    env = gym.make("CLT-Town-v0", task=task, map_name=map_name, actions=ACTIONS,
                   backend={"kind": "mock", "ticks_per_step": TICKS_PER_STEP})
    env = gym.wrappers.FlattenObservation(gym.wrappers.FilterObservation(env, ["stats"]))
    return FixedTrial(env, trial_seed) if trial_seed is not None else env


def mean_return(model, env, episodes: int) -> float:
    """The deterministic policy's mean return over ``episodes`` (a VecEnv of one env)."""
    totals = []
    for _ in range(episodes):
        obs, total, done = env.reset(), 0.0, False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, dones, _ = env.step(action)
            total, done = total + float(env.get_original_reward()[0]), bool(dones[0])
        totals.append(total)
    return float(np.mean(totals))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=8192)
    parser.add_argument("--envs", type=int, default=1, help="parallel envs (a mock server each)")
    parser.add_argument("--task", default="cake")
    parser.add_argument("--map", default="low", choices=["low", "medium", "high"])
    parser.add_argument("--trial-seed", type=int, default=0, help="every episode on this trial seed's town")
    parser.add_argument("--new-town-each-episode", action="store_true", help="ignore --trial-seed")
    parser.add_argument("--seed", type=int, default=0, help="PPO's seed")
    args = parser.parse_args()
    try:
        from stable_baselines3 import PPO
        from stable_baselines3.common.env_util import make_vec_env
        from stable_baselines3.common.vec_env import SubprocVecEnv, VecNormalize
    except ImportError:
        print("ppo_town.py needs Stable-Baselines3: pip install -e '.[sb3]' (here: pip install torch==2.13.0 first, "
              "the CPU build on this machine's disk)", file=sys.stderr)
        return 2
    logging.basicConfig(level=logging.WARNING)
    import torch

    torch.set_num_threads(1)       # a tiny MLP: more threads only contend with the mock servers
    trial_seed = None if args.new_town_each_episode else args.trial_seed

    def make() -> gym.Env:
        return town(args.task, args.map, trial_seed)

    train = VecNormalize(make_vec_env(make, n_envs=args.envs, seed=args.seed,
                                      vec_env_cls=SubprocVecEnv if args.envs > 1 else None), norm_reward=False)
    model = PPO("MlpPolicy", train, n_steps=256, batch_size=64, learning_rate=3e-4, gamma=0.99, seed=args.seed, verbose=0)
    evaluate = VecNormalize(make_vec_env(make, n_envs=1, seed=args.seed + 1), norm_reward=False, training=False)
    try:
        evaluate.obs_rms = train.obs_rms
        before = mean_return(model, evaluate, episodes=3)
        started = time.perf_counter()
        model.learn(total_timesteps=args.timesteps)
        seconds = time.perf_counter() - started
        evaluate.obs_rms = train.obs_rms
        after = mean_return(model, evaluate, episodes=3)
    finally:
        train.close()
        evaluate.close()
    print(f"PPO on CLT-Town-v0 ({args.task}, {args.map} map): {args.timesteps} steps in {seconds:.0f} s "
          f"({args.timesteps / seconds:.0f} steps/s with training)")
    print(f"mean return of the deterministic policy: {before:g} before training, {after:g} after")
    return 0


if __name__ == "__main__":
    sys.exit(main())
