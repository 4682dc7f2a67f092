"""Median time of one A* query on the town maze over random free start/goal pairs.

    python benchmarks/astar.py [--pairs N] [--seed S] [--data DIR]
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import time

from clt_world import load_world
from harness.config import Config


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--data", default=os.environ.get("CLT_DATA") or str(Config().clt_dir))
    args = ap.parse_args()

    world = load_world(args.data)
    t0 = time.perf_counter()
    finder = world.paths
    _ = finder.components
    setup = time.perf_counter() - t0
    free = [(int(r), int(c)) for r, c in world.maze.free_cells]
    rng = random.Random(args.seed)
    pairs = [(rng.choice(free), rng.choice(free)) for _ in range(args.pairs)]
    times, lengths = [], []
    for a, b in pairs:
        t = time.perf_counter()
        path = finder.cell_path(a, b)
        times.append(time.perf_counter() - t)
        lengths.append(len(path))
    times.sort()
    print(f"maze {world.maze.shape[0]}x{world.maze.shape[1]}, {len(free)} free cells; precompute {setup * 1e3:.1f} ms")
    print(f"{len(pairs)} random free start/goal pairs, mean path {statistics.mean(lengths):.1f} cells")
    print(f"A* per query: median {statistics.median(times) * 1e3:.3f} ms, "
          f"p95 {times[int(0.95 * len(times))] * 1e3:.3f} ms, max {times[-1] * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
