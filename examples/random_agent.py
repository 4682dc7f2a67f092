"""A random agent on a registered Malmo mission: a few episodes, each one's return and end.

    python examples/random_agent.py [--env CLT-Town-v0] [--episodes 3] [--seed 0] [--backend mock|HOST:PORT]

The default backend is a mock server the env starts itself; ``--backend 127.0.0.1:9000`` plays the
same episodes on a Minecraft client started with ``launchClient.sh -port 9000 -env``.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym

import harness.gym  # noqa: F401  (registers the ids)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="CLT-Town-v0", help="a registered id (default CLT-Town-v0)")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0, help="the first episode's seed (then seed+1, ...)")
    parser.add_argument("--backend", default="mock", help="mock (default) or host:port of a Malmo client")
    args = parser.parse_args()
    env = gym.make(args.env, backend=args.backend)
    env.action_space.seed(args.seed)
    try:
        for episode in range(args.episodes):
            env.reset(seed=args.seed + episode)
            started, steps, total, done = time.perf_counter(), 0, 0.0, False
            while not done:
                _, reward, terminated, truncated, info = env.step(env.action_space.sample())
                steps, total, done = steps + 1, total + reward, terminated or truncated
            rate = steps / (time.perf_counter() - started)
            print(f"episode {episode} (seed {args.seed + episode}): return {total:g} after {steps} steps, "
                  f"{info['ending']} ({rate:.0f} steps/s)")
    finally:
        env.close()


if __name__ == "__main__":
    main()
