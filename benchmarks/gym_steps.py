"""Steps per second of harness.gym's environments on the mock, next to the raw MalmoEnv client's.

    python benchmarks/gym_steps.py [--steps 2000] [--repeat 3] [--envs 2]

For two missions (the CLT town with its task, 32x24 frames, FullStats + NearbyEntities + Grid +
FullInventory; and Malmo's defaultflatworld.xml, 320x240 frames, FullStats only), with the agent
walking in a small circle, one episode each:

- raw client: ``MalmoEnvClient.step`` sending exactly the command lines the env sends;
- env: ``MissionEnv.step`` (the same Steps, plus actions -> commands and JSON -> arrays), and
  the env's own time per step outside the client's Step (less sensitive to the machine's load);
- vector env: ``AsyncVectorEnv`` over ``--envs`` mock servers (env steps per second, all envs
  counted), next to ``--envs`` raw clients in as many processes at once.

Each figure is the median of ``--repeat`` runs, with the range (this 2-core machine is shared, and
its timings vary by tens of percent from run to run).
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import time

import gymnasium as gym
import numpy as np

import harness.gym  # noqa: F401  (registers the ids)
from harness.gym import MissionEnv, vector_env
from harness.gym.actions import ActionMapping
from harness.malmo.backends import MockServer
from harness.malmo.client import MalmoEnvClient

LONG_MS = 10_000_000       # a time limit no run reaches
MISSIONS = {
    "CLT-Town-v0": {"time_limit_ms": LONG_MS},
    "Malmo-DefaultFlatWorld-v0": {},
}


def walking(space: gym.Space, steps: int) -> list:
    """Forward at full speed in a circle about 2 blocks across, its turn reversed every 100 steps
    (so the agent stays near its start, away from the town's exits)."""
    out = []
    for i in range(steps):
        action = np.zeros(space.shape, np.float32)
        action[0], action[3] = 1.0, 0.25 if (i // 100) % 2 == 0 else -0.25
        out.append(action)
    return out


def env_rate(env_id: str, steps: int, address: str) -> tuple[float, float]:
    """Steps per second, and the env's own microseconds per step (outside the client's Step)."""
    env = gym.make(env_id, backend=address, **MISSIONS[env_id]).unwrapped
    actions = walking(env.action_space, steps)
    env.reset(seed=0)
    client = env.service.client()
    client_step, in_client = client.step, [0.0]

    def timed_step(commands):
        t0 = time.perf_counter()
        try:
            return client_step(commands)
        finally:
            in_client[0] += time.perf_counter() - t0

    client.step = timed_step
    started = time.perf_counter()
    for action in actions:
        env.step(action)
    seconds = time.perf_counter() - started
    env.close()
    return steps / seconds, (seconds - in_client[0]) / steps * 1e6


def raw_rate(env_id: str, steps: int, address: str, queue=None) -> float:
    """The raw client on the same mission, sending what the env would send."""
    env: MissionEnv = gym.make(env_id, backend=address, **MISSIONS[env_id]).unwrapped
    xml = env.source.document(0).xml
    mapping = ActionMapping(env.handlers, commands=["ContinuousMovementCommands"])
    mapping.reset()
    lines = [mapping.commands(a) for a in walking(env.action_space, steps)]
    host, port = address.rsplit(":", 1)
    client = MalmoEnvClient(host, int(port))
    client.start_mission(xml)
    started = time.perf_counter()
    for commands in lines:
        client.step(commands)
    rate = steps / (time.perf_counter() - started)
    client.close()
    if queue is not None:
        queue.put(rate)
    return rate


def parallel_raw_rate(env_id: str, steps: int, addresses: list[str]) -> float:
    """Raw clients in as many processes at once, one mock each: steps per second, all counted."""
    queue: multiprocessing.Queue = multiprocessing.Queue()
    workers = [multiprocessing.Process(target=raw_rate, args=(env_id, steps, a, queue)) for a in addresses]
    for w in workers:
        w.start()
    rates = [queue.get() for _ in workers]
    for w in workers:
        w.join()
    return sum(rates)


def vector_rate(env_id: str, steps: int, n: int) -> float:
    envs = vector_env(env_id, n, **MISSIONS[env_id])
    actions = walking(envs.single_action_space, steps)
    envs.reset(seed=0)
    started = time.perf_counter()
    for action in actions:
        envs.step(np.stack([action] * n))
    rate = n * steps / (time.perf_counter() - started)
    envs.close()
    return rate


def summary(rates: list[float]) -> str:
    return f"{statistics.median(rates):7.0f} steps/s  ({min(rates):.0f}-{max(rates):.0f})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--envs", type=int, default=2, help="envs in the vector env (default 2)")
    args = ap.parse_args()
    servers = [MockServer() for _ in range(args.envs)]
    addresses = [str(s.address) for s in servers]
    try:
        for env_id in MISSIONS:
            steps = min(args.steps, 1900) if env_id == "Malmo-DefaultFlatWorld-v0" else args.steps   # 2000-tick limit
            runs: dict[str, list[float]] = {"raw": [], "env": [], "own": [], "raw_n": [], "vector": []}
            for _ in range(args.repeat):
                runs["raw"].append(raw_rate(env_id, steps, addresses[0]))
                rate, own = env_rate(env_id, steps, addresses[0])
                runs["env"].append(rate)
                runs["own"].append(own)
                runs["raw_n"].append(parallel_raw_rate(env_id, steps, addresses))
                runs["vector"].append(vector_rate(env_id, steps, args.envs))
            print(f"{env_id} ({steps} steps, median of {args.repeat}):")
            print(f"  raw client                      {summary(runs['raw'])}")
            print(f"  env                             {summary(runs['env'])}")
            print(f"    of which the env's own work   {statistics.median(runs['own']):7.0f} us/step "
                  f"({min(runs['own']):.0f}-{max(runs['own']):.0f}; the rest is the client's Step)")
            print(f"  raw clients, {args.envs} processes          {summary(runs['raw_n'])}")
            print(f"  vector env, {args.envs} mocks (async)       {summary(runs['vector'])}")
    finally:
        for s in servers:
            s.stop()


if __name__ == "__main__":
    main()
