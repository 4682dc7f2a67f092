"""Malmo's drawing and vanilla's items inside blocks, observed over TCP as a client sees them.

Facts: ../shared/malmo/REFERENCE.md section 9 (drawing in document order; which primitives clear
entities) and ../shared/minecraft/PHYSICS.md section 5 ("Items inside blocks"). The agent stands
at (0.5, 4, 0.5) on ground whose top is y = 3; the items are drawn six blocks east of it, out of
its reach however they are pushed, and it looks at them from two blocks south of their column.

An item pushed up through a block is pushed again on every tick its box still meets the block;
once its centre has passed the block's top the block it tests is the air above, whose west face
(at the same distance, 0.5, as the others) wins over up, so some items rise onto the top and
others pop off westwards, as in the game; which, depends on the push's random draws.
"""

from __future__ import annotations

import pytest

from mock_client import Client
from mock_missions import FLOOR_Y, MissionParts, mission_init, representative_mission

#: Where the test items are drawn: six blocks east of the agent's start.
X, Z = 6, 0
WIDE = (20, 8, 20)       # sees every item of the drawing wherever it ends
GROUND = (3, 1, 3)       # the missions' item_obs: |dy| < 1 from the feet
AWAY = (X + 0.5, Z - 8.5)   # out of reach of every column the tests draw in


def world_after(mock, drawing: str, ticks: int = 40, ranges=WIDE, at=AWAY) -> list[dict]:
    """The items of ``item_obs`` after ``ticks`` ticks of a world drawn with ``drawing`` (after
    the representative mission's walls, in document order), seen from ``at`` (the agent is
    teleported there on the first tick), the agent left out."""
    parts = MissionParts(items=[], blocks=[], extra_drawing=drawing, ranges=ranges)
    with Client(mock.port) as client:
        client.start(mission_init(representative_mission(parts)))
        commands = [f"tp {at[0]} {FLOOR_Y} {at[1]}"] + [""] * (ticks - 1)
        obs = [client.step(c).obs for c in commands][-1]
        return [e for e in obs["item_obs"] if e["name"] != "Agent"]


def on_top_or_off_west(seen: dict, top: float, column: int = X) -> str:
    """Where an item pushed out of its column's block ended: ``top`` (on the block, in its
    column) or ``west`` (on the ground west of the column); fails on anything else."""
    if (seen["x"], seen["y"]) == (column + 0.5, top):
        return "top"
    assert seen["x"] < column and seen["y"] == float(FLOOR_Y), seen
    return "west"


def item(y: int, kind: str = "diamond", x: int = X, z: int = Z) -> str:
    return f'<DrawItem x="{x}" y="{y}" z="{z}" type="{kind}"/>'


def block(y: int, kind: str = "stone", x: int = X, z: int = Z) -> str:
    return f'<DrawBlock x="{x}" y="{y}" z="{z}" type="{kind}"/>'


def test_an_uncovered_item_rests_on_the_ground_and_is_seen_from_it(mock):
    [seen] = world_after(mock, item(FLOOR_Y + 1), ranges=GROUND, at=(X + 0.5, Z + 2.5))   # drawn at 5, falls
    assert (seen["x"], seen["y"], seen["z"]) == (X + 0.5, float(FLOOR_Y), Z + 0.5)


KINDS = ("diamond", "apple", "book", "coal", "bone", "egg", "arrow", "paper", "stick", "sugar", "bowl", "flint")


def covered(y: int, columns=range(-5, 7)) -> str:
    """Items of different kinds drawn in a row of columns along z, each then covered by a block."""
    return "".join(item(y, KINDS[i], z=z) + block(y, z=z) for i, z in enumerate(columns))


def test_items_under_a_later_draw_block_rise_through_it(mock):
    ends = [on_top_or_off_west(seen, FLOOR_Y + 2.0) for seen in world_after(mock, covered(FLOOR_Y + 1))]
    assert len(ends) == 12 and {"top", "west"} <= set(ends)         # the authors' y = 5 for both


def test_an_item_on_a_block_top_is_out_of_a_yrange_1_range_from_the_ground(mock):
    for y in (FLOOR_Y + 1, FLOOR_Y):       # the authors' y = 5 for the rest; 4 for the first of each
        drawing = covered(y)
        lifted = [e for e in world_after(mock, drawing) if on_top_or_off_west(e, y + 1.0) == "top"]
        assert lifted and all(e["motionY"] == 0.0 for e in lifted)
        for e in lifted:                  # seen from two blocks south of its column, on the ground
            near = world_after(mock, drawing, ranges=GROUND, at=(e["x"], e["z"] + 2))
            assert e["name"] not in {n["name"] for n in near}      # |dy| = 2, or 1 = yrange: strict


def test_the_first_push_adds_between_0_1_and_0_3_upward_and_ignores_the_block(mock):
    [first] = world_after(mock, item(FLOOR_Y + 1) + block(FLOOR_Y + 1), ticks=1)
    rise = first["y"] - (FLOOR_Y + 1.5)                     # drawn at the block's centre height
    # gravity 0.04 first, then the push 0.1 + 0.2 u, then the move through the block, then drag
    assert 0.1 - 0.04 <= rise <= 0.3 - 0.04
    assert first["motionY"] == pytest.approx(rise * 0.98)


def test_an_item_under_two_stacked_blocks_goes_west_and_lands(mock):
    [moved] = world_after(mock, item(FLOOR_Y + 1) + block(FLOOR_Y + 1) + block(FLOOR_Y + 2), ticks=60)
    assert moved["x"] < X                                   # out of the column's west face
    assert moved["y"] == float(FLOOR_Y) and moved["motionX"] == 0.0   # landed on the ground beside it


def test_an_item_under_a_later_cuboid_is_gone(mock):
    cuboid = f'<DrawCuboid x1="{X - 1}" y1="{FLOOR_Y}" z1="{Z - 1}" x2="{X + 1}" y2="{FLOOR_Y + 1}" z2="{Z + 1}" type="stone"/>'
    assert world_after(mock, item(FLOOR_Y) + cuboid) == []


def test_a_cuboid_one_block_thick_clears_nothing(mock):
    # its box runs from corner y to the same corner y: no volume, so the item stays, pushed up
    cuboid = f'<DrawCuboid x1="{X - 1}" y1="{FLOOR_Y}" z1="{Z - 1}" x2="{X + 1}" y2="{FLOOR_Y}" z2="{Z + 1}" type="stone"/>'
    [lifted] = world_after(mock, item(FLOOR_Y) + cuboid)
    assert on_top_or_off_west(lifted, FLOOR_Y + 1.0) in ("top", "west")


def test_a_cuboid_ending_at_the_item_column_leaves_it(mock):
    # the box ends at x2, not x2 + 1: an item in the cuboid's last column is not removed
    cuboid = f'<DrawCuboid x1="{X - 2}" y1="{FLOOR_Y}" z1="{Z - 1}" x2="{X}" y2="{FLOOR_Y + 1}" z2="{Z + 1}" type="air"/>'
    [left] = world_after(mock, item(FLOOR_Y) + cuboid)
    assert (left["x"], left["y"]) == (X + 0.5, float(FLOOR_Y))


def test_a_draw_block_over_a_standing_item_removes_nothing(mock):
    drawing = item(FLOOR_Y) + block(FLOOR_Y, "air") + block(FLOOR_Y)
    [kept] = world_after(mock, drawing)
    assert on_top_or_off_west(kept, FLOOR_Y + 1.0) in ("top", "west")


def test_a_line_clears_around_block_corners_not_cells(mock):
    # A line's block at (x, y, z) clears the box 0.5 around that corner: the item of the cell
    # below it (its box starts 0.5 above its floor) is removed, the item of its own cell is not.
    above = f'<DrawLine x1="{X}" y1="{FLOOR_Y + 1}" z1="{Z}" x2="{X}" y2="{FLOOR_Y + 1}" z2="{Z + 2}" type="glass"/>'
    assert world_after(mock, item(FLOOR_Y) + above) == []
    own = f'<DrawLine x1="{X}" y1="{FLOOR_Y}" z1="{Z}" x2="{X}" y2="{FLOOR_Y}" z2="{Z + 2}" type="glass"/>'
    [lifted] = world_after(mock, item(FLOOR_Y) + own)
    assert on_top_or_off_west(lifted, FLOOR_Y + 1.0) in ("top", "west")


def test_items_drawn_after_a_cuboid_are_not_cleared_by_it(mock):
    cuboid = f'<DrawCuboid x1="{X - 1}" y1="{FLOOR_Y}" z1="{Z - 1}" x2="{X + 1}" y2="{FLOOR_Y + 1}" z2="{Z + 1}" type="air"/>'
    [kept] = world_after(mock, cuboid + item(FLOOR_Y))
    assert kept["y"] == float(FLOOR_Y)


def test_a_drawing_settles_the_same_way_every_time(mock):
    first = world_after(mock, covered(FLOOR_Y + 1))
    again = world_after(mock, covered(FLOOR_Y + 1))
    assert [(e["name"], e["x"], e["y"], e["z"]) for e in first] == [(e["name"], e["x"], e["y"], e["z"]) for e in again]
