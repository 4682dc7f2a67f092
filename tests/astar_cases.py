"""The A* cases whose answers ``tests/data/astar_paths.json.gz`` holds: many start/goal pairs on the
town's maze (the coarse PathFinder, with and without the exit zones) and on a mission's block map
with scattered blocked columns (BlockMap.path, with and without them). The file was written by
the code before the two shared one A* (``python tests/astar_cases.py``); the test compares every
answer, ties included, against it."""

from __future__ import annotations

import gzip
import json
import random
from pathlib import Path

from harness.agent.local_map import BlockMap
from harness.agent.session import navigator
from harness.config import Config
from clt_world import World
from clt_world.mission_terms import BLOCK_OBS_MAX, BLOCK_OBS_MIN

GOLDEN = Path(__file__).parent / "data" / "astar_paths.json.gz"


def maze_cases(world: World, n: int = 400, seed: int = 1) -> list[tuple[str, tuple, tuple]]:
    """(finder, start cell, goal cell) pairs of free cells in the same part of the maze."""
    nav = navigator(world, Config())
    draws = random.Random(seed)
    out = []
    for name, finder in (("plain", nav.plain), ("safe", nav.safe)):
        cells = [tuple(int(v) for v in c) for c in finder.maze.free_cells]
        while len([c for c in out if c[0] == name]) < n:
            a, b = draws.choice(cells), draws.choice(cells)
            if finder.components[a] == finder.components[b]:
                out.append((name, a, b))
    return out


def block_map(world: World, seed: int = 2, blocked_share: float = 0.04) -> BlockMap:
    """The mission's block map prior with a share of its open columns blocked at random."""
    nav = navigator(world, Config())
    prior, x0, z0, zone = nav._prior
    bmap = BlockMap(prior, x0, z0, zone, 4.0, BLOCK_OBS_MIN, BLOCK_OBS_MAX)   # the generated missions' grid
    draws = random.Random(seed)
    for i in range(len(bmap.open)):
        if bmap.open[i] and draws.random() < blocked_share:
            bmap.set_column(i, False)
    return bmap


def block_cases(bmap: BlockMap, n: int = 900, seed: int = 3) -> list[tuple[tuple, tuple, bool]]:
    """(start, goal, avoid_exits): points up to 8, 15 or 30 blocks apart, anywhere on the map."""
    draws = random.Random(seed)
    out = []
    while len(out) < n:
        sx, sz = bmap.x0 + draws.uniform(0, bmap.nx), bmap.z0 + draws.uniform(0, bmap.nz)
        reach = draws.choice((8, 15, 30))
        goal = (sx + draws.uniform(-reach, reach), sz + draws.uniform(-reach, reach))
        out.append(((round(sx, 3), round(sz, 3)), (round(goal[0], 3), round(goal[1], 3)), draws.random() < 0.5))
    return out


def answers(world: World) -> dict:
    nav = navigator(world, Config())
    finders = {"plain": nav.plain, "safe": nav.safe}
    maze = [finders[name].cell_path(a, b) for name, a, b in maze_cases(world)]
    bmap = block_map(world)
    blocks = []
    for start, goal, avoid in block_cases(bmap):
        points, reached = bmap.path(start, goal, avoid)
        blocks.append([[list(p) for p in points], reached])
    return {"maze": [[list(c) for c in path] for path in maze], "blocks": blocks}


if __name__ == "__main__":
    from clt_world import load_world

    GOLDEN.parent.mkdir(exist_ok=True)
    with gzip.open(GOLDEN, "wt", encoding="utf-8") as f:
        json.dump(answers(load_world(Config().clt_dir)), f)
    print(f"wrote {GOLDEN}")
