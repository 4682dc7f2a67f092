"""Detours at block resolution from what the agent sees (its 7 x 3 x 7 block_obs grid)."""

from __future__ import annotations

import numpy as np

from harness.agent.local_map import detour, standable


def grid_with(obstacles: dict[tuple[int, int, int], str], floor: str = "double_stone_slab") -> list[str]:
    """A block_obs grid (x fastest, then z, then y; y -1..1) with ``obstacles`` at (dx, dy, dz)."""
    out = []
    for y in (-1, 0, 1):
        for z in range(-3, 4):
            for x in range(-3, 4):
                out.append(obstacles.get((x, y, z), floor if y == -1 else "air"))
    return out


def test_standable_reads_feet_and_head_levels():
    g = grid_with({(1, 0, 0): "stone", (2, 1, 0): "stone", (-1, 0, 0): "carpet", (0, 0, 2): "fence",
                   (0, 0, -2): "red_flower"})
    free = standable(g)
    assert free.shape == (7, 7)
    assert not free[3, 4]          # a block at the feet
    assert not free[3, 5]          # a block at head height
    assert free[3, 2]              # a carpet is walked over
    assert not free[5, 3]          # a fence is not
    assert free[1, 3]              # flowers do not collide
    assert free[3, 3]


def test_detour_goes_round_a_wall_through_its_gap():
    # a wall along dz = -1 from dx = -3 to 1, the gap at dx = 2, 3; the goal is due north
    wall = {(dx, 0, -1): "cobblestone_wall" for dx in range(-3, 2)}
    route = detour(grid_with(wall), 10.5, 20.5, goal=(10.5, 14.5))
    assert route is not None
    cells = [(int(np.floor(x)) - 10, int(np.floor(z)) - 20) for x, z in route]
    assert all((dx, dz) not in {(c[0], c[2]) for c in wall} for dx, dz in cells)
    assert any(dx >= 2 and dz == -1 for dx, dz in cells)         # through the gap
    assert route[-1][1] < 20.5 - 2                                 # ends well north of the start


def test_no_detour_when_nothing_visible_is_nearer():
    wall = {(dx, 0, -1): "stone" for dx in range(-3, 4)}
    assert detour(grid_with(wall), 10.5, 20.5, goal=(10.5, 10.5)) is None


def test_an_agent_beside_a_fence_post_starts_on_its_own_side():
    # the agent's floored position is the fence's column (it stands just south of the post)
    fence = {(dx, 0, 0): "fence" for dx in range(-3, 4)}
    route = detour(grid_with(fence), 10.5, 20.95, goal=(10.5, 15.5))
    assert route is None           # the fence spans the whole view: no way north that it can see
