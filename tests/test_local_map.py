"""The block map: what the agent sees (its 7 x 3 x 7 block_obs grid) over what it was told, and paths on it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from clt_world.mission_terms import BLOCK_OBS_MAX, BLOCK_OBS_MIN
from harness.agent.local_map import BlockMap, standable

GRID = (BLOCK_OBS_MIN, BLOCK_OBS_MAX)   # the missions' block_obs, as the generator writes it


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
    free = standable(g, *GRID)
    assert free.shape == (7, 7)
    assert not free[3, 4]          # a block at the feet
    assert not free[3, 5]          # a block at head height
    assert free[3, 2]              # a carpet is walked over
    assert not free[5, 3]          # a fence is not
    assert free[1, 3]              # flowers do not collide
    assert free[3, 3]


def open_map(blocked: set[tuple[int, int]] = frozenset(), size: int = 20) -> BlockMap:
    """A size x size map with column (0, 0) at world (0, 0), open but for ``blocked`` (x, z)."""
    prior = np.ones((size, size), dtype=bool)
    for x, z in blocked:
        prior[z, x] = False
    return BlockMap(prior, 0, 0, np.zeros_like(prior), 4.0, *GRID)


def columns(points, start):
    """Every column a body of the player's half-width overlaps along the straight pieces."""
    out, a = set(), start
    for b in points:
        for k in range(41):
            x, z = a[0] + (b[0] - a[0]) * k / 40, a[1] + (b[1] - a[1]) * k / 40
            out |= {(int(np.floor(x + dx)), int(np.floor(z + dz))) for dx in (-0.3, 0.3) for dz in (-0.3, 0.3)}
        a = b
    return out


def test_a_path_goes_round_a_wall_through_its_gap():
    wall = {(x, 10) for x in range(0, 20) if x != 9}                 # one open column at x = 9
    m = open_map(wall)
    start, goal = (5.5, 15.5), (5.5, 4.5)
    assert not m.clear(start, goal)
    points, reached = m.path(start, goal)
    assert reached and points[-1] == goal
    assert all(m.clear(a, b) for a, b in zip([start, *points], points))
    assert not columns(points, start) & wall
    assert any(abs(x - 9.5) < 0.01 for x, _ in points)             # through the gap


def test_no_corner_is_cut_between_two_diagonal_blocks():
    m = open_map({(5, 5), (6, 6)})
    assert not m.clear((5.5, 6.5), (6.5, 5.5))                       # squeezing between them
    assert m.clear((4.5, 6.5), (4.5, 3.5))


def test_a_blocked_goal_is_stood_in_for_by_the_nearest_open_column():
    m = open_map({(10, 10)})
    points, reached = m.path((3.5, 10.5), (10.5, 10.5))
    assert reached and points[-1] == (9.5, 10.5)


def test_a_walled_in_goal_is_unreachable_and_the_path_ends_nearest_to_it():
    ring = {(x, z) for x in range(8, 15) for z in range(8, 15) if max(abs(x - 11), abs(z - 11)) == 3}
    m = open_map(ring)
    points, reached = m.path((2.5, 11.5), (11.5, 11.5))
    assert not reached
    assert np.hypot(points[-1][0] - 11.5, points[-1][1] - 11.5) == 4.0  # just outside the ring
    assert not columns(points, (2.5, 11.5)) & ring


def test_what_is_seen_overrides_the_prior_and_what_was_walked_into_stays_blocked():
    m = open_map({(10, 10)})
    before = m.version
    # standing at (10.5, 12.5): the grid's (dx, dz) = (0, -2) is column (10, 10), seen open now
    m.observe(10.5, 4.0, 12.5, grid_with({(1, 0, 0): "stone"}))
    assert m.passable(m.index(10.5, 10.5)) and not m.passable(m.index(11.5, 12.5))
    assert m.version > before
    m.mark_blocked(9.5, 12.5)
    m.observe(10.6, 4.0, 12.4, grid_with({}))
    assert not m.passable(m.index(9.5, 12.5))
    m.observe(10.5, 5.0, 12.5, grid_with({(0, 0, 1): "stone"}))      # not from the ground: ignored
    assert m.passable(m.index(10.5, 13.5))



def test_a_column_walked_into_stays_blocked_when_first_seen_open_and_one_blocked_overhead_is_blocked():
    m = open_map()
    m.mark_blocked(12.5, 12.5)        # walked into before it was ever seen
    # standing at (10.5, 12.5): the grid's (dx, dz) = (2, 0) is column (12, 12), air to the top
    m.observe(10.5, 4.0, 12.5, grid_with({(1, 1, 0): "stone"}))        # a block at head height only
    assert not m.passable(m.index(12.5, 12.5))
    assert not m.passable(m.index(11.5, 12.5))
    assert m.passable(m.index(9.5, 12.5))

def _crosses(a, b, cx, cz, half):
    """Whether the straight move a -> b of a body of half-width ``half`` enters column (cx, cz)
    by more than rounding: sampled finely along the move (a slow, independent check of
    BlockMap.clear)."""
    lo, hi = -half + 1e-9, 1 + half - 1e-9
    for k in range(401):
        t = k / 400
        x, z = a[0] * (1 - t) + b[0] * t, a[1] * (1 - t) + b[1] * t
        if cx + lo < x < cx + hi and cz + lo < z < cz + hi:
            return True
    return False


@settings(max_examples=200, deadline=None)
@given(blocked=st.sets(st.tuples(st.integers(0, 11), st.integers(0, 11)), max_size=12),
       a=st.tuples(st.floats(-1, 13), st.floats(-1, 13)), b=st.tuples(st.floats(-1, 13), st.floats(-1, 13)),
       half=st.sampled_from([0.3, 0.4]))
def test_a_move_is_clear_unless_the_body_enters_a_blocked_column(blocked, a, b, half):
    """On and off the map's edge (columns off the map are blocked); the columns the body
    overlaps where it stands do not count."""
    m = open_map(blocked, size=12)
    here = {(int(np.floor(a[0] + dx)), int(np.floor(a[1] + dz))) for dx in (-0.3, 0.3) for dz in (-0.3, 0.3)}
    closed = {(x, z) for x in range(-3, 16) for z in range(-3, 16)
              if not (0 <= x < 12 and 0 <= z < 12) or (x, z) in blocked}
    entered = [c for c in closed - here if _crosses(a, b, *c, half)]
    clear = m.clear(a, b, half=half)
    if entered:
        assert not clear, entered
    elif clear is False:         # only a graze the sampling missed may tell them apart
        assert any(_crosses(a, b, *c, half + 1e-2) for c in closed - here)




def test_a_grid_of_another_size_than_the_mission_s_is_refused_by_name():
    m = open_map()
    with pytest.raises(ValueError, match=r"a grid of 146 blocks does not match \(-3, -1, -3\)\.\.\(3, 1, 3\)"):
        m.observe(10.5, 4.0, 12.5, grid_with({})[:-1])
    with pytest.raises(ValueError, match=r"a grid of 146 blocks"):
        standable(grid_with({})[:-1], *GRID)
