"""The ``built`` town (``mission.world: built``): the authors' town drawn from their published
data alone, so any Malmo client can run the experiment without their world save.

How it is drawn (blocks from ``clt_world/data/town_palette.yaml``, none of them an item's type):
1. The ground: a ``FlatWorldGenerator`` whose top layer, at y = 3, is the street block; the
   agent walks at y = 4.
2. The walls: maze.xlsx's 50 x 50 cells cover the town's extent (x -7..229, z 587..797, so a
   cell is 4.72 x 4.2 blocks). A block column belongs to the cell holding its centre
   (x + 0.5, z + 0.5); the columns of blocked cells are walls, 2 blocks high from y = 4 (a player
   cannot jump them), except inside any of the 18 location rectangles (bounds inclusive), which
   are carved free on every map, so the town's geometry, like the maze, is the same on all three.
   Wall columns are drawn as merged ``DrawCuboid`` runs: each row's runs along x, and a run
   repeated on the next rows grows into one cuboid (about a hundred cuboids in all).
3. The floors: each location of the map gets a ``DrawCuboid`` at y = 3 over its rectangle in its
   own block; the other locations' rectangles keep the street ground.
4. The entrances stay open: each location's entrance point lies on its rectangle's edge in a free
   maze cell, so no wall column separates it from the street.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from clt_world import World
from clt_world.mission_terms import FLOOR_Y, GROUND_Y
from mission_xml.datafiles import whole_number
from mission_xml.drawing import Cuboid
from mission_xml.palette import load_palette


def column_origin(world: World) -> tuple[int, int]:
    """World (x, z) of the block column at index [0, 0] of :func:`wall_mask`."""
    e = world.town.extent
    return whole_number(e.xmin, "map.xlsx (map)"), whole_number(e.zmin, "map.xlsx (map)")


@lru_cache(maxsize=4)
def wall_mask(world: World) -> np.ndarray:
    """Boolean [z, x] over the extent's block columns: True where a wall stands."""
    maze, e = world.maze, world.town.extent
    x0, z0 = column_origin(world)
    xs = np.arange(x0, whole_number(e.xmax, "map.xlsx (map)"))
    zs = np.arange(z0, whole_number(e.zmax, "map.xlsx (map)"))
    dx, dz = maze.cell_size
    rows, cols = maze.shape
    col = np.clip(np.floor((xs + 0.5 - e.xmin) / dx).astype(int), 0, cols - 1)
    row = np.clip(np.floor((zs + 0.5 - e.zmin) / dz).astype(int), 0, rows - 1)
    mask = maze.blocked[np.ix_(row, col)].copy()
    for loc in world.town.all_locations:
        r = loc.rect
        mask[np.ix_((zs >= r.zmin) & (zs <= r.zmax), (xs >= r.xmin) & (xs <= r.xmax))] = False
    mask.setflags(write=False)
    return mask


def merged_rectangles(mask: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Rectangles (row0, row1, col0, col1), inclusive, that together cover exactly the True cells
    of ``mask``: runs along each row, merged with the identical runs of the rows below."""
    done: list[tuple[int, int, int, int]] = []
    open_runs: dict[tuple[int, int], int] = {}  # (col0, col1) -> first row
    for r in range(mask.shape[0] + 1):
        runs = set(_runs(mask[r])) if r < mask.shape[0] else set()
        for run in sorted(set(open_runs) - runs):
            done.append((open_runs.pop(run), r - 1, *run))
        for run in runs:
            open_runs.setdefault(run, r)
    return sorted(done)


def _runs(row: np.ndarray) -> list[tuple[int, int]]:
    edges = np.diff(np.concatenate(([0], row.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1).tolist(), (np.flatnonzero(edges == -1) - 1).tolist()))


@lru_cache(maxsize=8)
def town_cuboids(world: World, map_name: str) -> tuple[Cuboid, ...]:
    """The walls, then the floors of the map's locations."""
    palette = load_palette()
    x0, z0 = column_origin(world)
    top = GROUND_Y + palette.wall_height - 1
    walls = [Cuboid(palette.wall.type, x0 + c0, GROUND_Y, z0 + r0, x0 + c1, top, z0 + r1, palette.wall.variant)
             for r0, r1, c0, c1 in merged_rectangles(wall_mask(world))]
    floors = []
    for loc in world.town.locations(map_name):
        r, floor = loc.rect, palette.floor(loc.name)
        where = f"map.xlsx ({loc.name})"
        floors.append(Cuboid(floor.type, whole_number(r.xmin, where), FLOOR_Y, whole_number(r.zmin, where),
                             whole_number(r.xmax, where), FLOOR_Y, whole_number(r.zmax, where), floor.variant))
    return (*walls, *floors)
