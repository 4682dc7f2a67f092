"""Where the agent starts a mission.

A trial's first mission starts where the authors' ``get_Placement`` put it: ``random.seed(seed)``,
then x = randint(xmin, xmax) + 0.5 and z = randint(zmin, zmax) + 0.5 over the town's extent (the
``map`` row of map.xlsx); every later mission starts where the previous one ended. Either way the
point is snapped to the nearest free maze cell, as the authors' ``nearest_pos`` did (with the
harness's own :meth:`~clt_world.Maze.snap`).
"""

from __future__ import annotations

import math
import random

from clt_world import World
from mission_xml.datafiles import whole_number


def agent_start(world: World, seed: int) -> tuple[float, float]:
    """The trial's first start (x, z) for ``seed``."""
    rng = random.Random(seed)  # the same stream as their random.seed(seed)
    e = world.town.extent
    x = rng.randint(whole_number(e.xmin, "map.xlsx (map)"), whole_number(e.xmax, "map.xlsx (map)")) + 0.5
    z = rng.randint(whole_number(e.zmin, "map.xlsx (map)"), whole_number(e.zmax, "map.xlsx (map)")) + 0.5
    return start_position(world, (x, z))


def start_position(world: World, at: tuple[float, float]) -> tuple[float, float]:
    """``at`` snapped to the nearest free maze cell; if the block column under it is still a wall
    column (a point near a cell's edge whose column centre lies in the blocked neighbour), the free
    cell's centre instead."""
    maze = world.maze
    x, z = maze.snap(*at)
    if not maze.is_free(maze.cell_of(math.floor(x) + 0.5, math.floor(z) + 0.5)):
        x, z = maze.centre(maze.nearest_free(x, z))
    return (x, z)
