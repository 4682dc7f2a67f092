"""The agent's surroundings at block resolution, read from its ``block_obs`` grid.

The coarse maze (cells of 4.72 x 4.2 blocks) knows the town's walls but not the blocks drawn
inside a location or a fence across a street. When the agent is stuck, it looks at the 7 x 3 x 7
blocks around it (Malmo's Grid: x fastest, then z, then y; here y = -1..1 relative to its feet),
marks the columns it can stand in (the block at its feet no higher than a step, nothing at head
height) and searches a short detour, within what it sees, to the visible column nearest to where
it is going. Pure: block names in, world points out.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence

import numpy as np

from harness.world.blocks import collision_top
from mission_xml.geometry import BLOCK_OBS_MAX, BLOCK_OBS_MIN

STEP_HEIGHT = 0.6       # a player walks up this much without jumping
GRID_MIN, GRID_MAX = BLOCK_OBS_MIN, BLOCK_OBS_MAX   # the missions' block_obs grid

Point = tuple[float, float]


def standable(grid: Sequence[str], gmin: tuple[int, int, int] = GRID_MIN,
              gmax: tuple[int, int, int] = GRID_MAX) -> np.ndarray:
    """Boolean [dz, dx] over the grid's columns: True where the agent can stand at its feet level."""
    nx, ny, nz = (gmax[i] - gmin[i] + 1 for i in range(3))
    if len(grid) != nx * ny * nz or not gmin[1] <= 0 < gmax[1]:
        raise ValueError(f"a grid of {len(grid)} blocks does not match {gmin}..{gmax} with feet and head levels")
    layers = np.array(grid, dtype=object).reshape(ny, nz, nx)
    feet, head = layers[-gmin[1]], layers[1 - gmin[1]]
    tops = np.vectorize(lambda n: collision_top(n) if n else 0.0, otypes=[float])
    return (tops(feet) <= STEP_HEIGHT) & (tops(head) == 0.0)


def detour(grid: Sequence[str], x: float, z: float, goal: Point, min_gain: float = 1.0,
           gmin: tuple[int, int, int] = GRID_MIN, gmax: tuple[int, int, int] = GRID_MAX) -> list[Point] | None:
    """Block-centre waypoints from the agent's column to the visible standable column nearest to
    ``goal``, or None when no such column is at least ``min_gain`` blocks nearer than where it is.
    Steps are 4-connected, or diagonal where both sides are free (so corners are not cut)."""
    free = standable(grid, gmin, gmax)
    fx, fz = math.floor(x), math.floor(z)
    nz, nx = free.shape

    def centre(cell: tuple[int, int]) -> Point:
        return (fx + cell[1] + gmin[0] + 0.5, fz + cell[0] + gmin[2] + 0.5)

    start = (-gmin[2], -gmin[0])            # the agent's own column: row dz, column dx
    if not free[start]:
        # it shares its column with a thin obstacle (a fence post): it stands in the free
        # neighbouring column nearest to its real position
        around = [(start[0] + dr, start[1] + dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
        around = [n for n in around if free[n]]
        if not around:
            return None
        start = min(around, key=lambda n: (math.dist(centre(n), (x, z)), n))

    parent = {start: start}
    queue = deque([start])
    while queue:
        r, c = queue.popleft()
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)):
            n = (r + dr, c + dc)
            if not (0 <= n[0] < nz and 0 <= n[1] < nx) or n in parent or not free[n]:
                continue
            if dr and dc and not (free[r + dr, c] and free[r, c + dc]):
                continue
            parent[n] = (r, c)
            queue.append(n)
    here = math.dist((x, z), goal)
    best = min(parent, key=lambda cell: (math.dist(centre(cell), goal), cell))
    if math.dist(centre(best), goal) > here - min_gain:
        return None
    path = [best]
    while path[-1] != start:
        path.append(parent[path[-1]])
    return [centre(cell) for cell in reversed(path[:-1])]
