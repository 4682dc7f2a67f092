"""The teleporting walker's world: the collision boxes, bare floors and slipperiness its model walks
on, read from the block map and kept only while the map stays the same (a kept answer from before
a change would let the walker through a new wall, or stop it at one gone)."""

from __future__ import annotations

from harness.agent.motion import KnownBlocks
from test_local_map import grid_with, open_map

FEET = (5.5, 4.0, 5.5)     # where the body stands when it sees the grids below; column (5, 5)


def above_floor(known: KnownBlocks, x: int, z: int):
    """The column's boxes that reach above the floor's top (y 4): what stops a walker on it."""
    return [b for b in known.column(x, z)[0] if b[4] > 4.0]


def test_unseen_columns_are_what_the_map_was_told():
    known = KnownBlocks(open_map(blocked={(2, 3)}))
    assert known.column(4, 4)[:2] == (((4, 3.0, 4, 5, 4.0, 5),), 4.0)      # open: floor at the feet
    boxes = known.column(2, 3)[0]
    assert boxes[0][4] >= 4.0 + 1.8 + 0.6                                   # blocked: a wall, not to be stepped onto
    assert known.column(-1, 0)[0][0][4] >= 4.0 + 1.8 + 0.6                  # off the map: a wall
    assert known.floor(3, 4, 3, 4) == 4.0
    assert known.floor(1, 2, 3, 3) is None


def test_seen_blocks_are_where_their_boxes_are():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone", (0, 0, 1): "carpet", (-1, 1, 0): "stone",
                                   (0, 0, -1): "fence", (1, -1, 1): "stone_slab"}))
    known = KnownBlocks(bmap)
    assert above_floor(known, 6, 5) == [(6, 4.0, 5, 7, 5.0, 6)]             # at the feet
    assert above_floor(known, 4, 5) == [(4, 5.0, 5, 5, 6.0, 6)]             # at head height
    assert known.column(5, 6)[1] == 4.0625                                  # a carpet: a floor a little higher
    fence = above_floor(known, 5, 4)
    assert fence and all(5 < x0 and x1 < 6 for x0, _, _, x1, _, _ in fence)  # only its post, mid-column
    assert known.column(6, 6)[1] == 3.5                                     # a slab in the floor: lower
    assert known.floor(5, 5, 5, 5) == 4.0
    assert known.floor(5, 5, 5, 6) is None                                  # floors of two heights


def test_slipperiness_is_the_seen_block_s_under_the_feet():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, -1, 0): "packed_ice", (0, -1, 1): "slime"}))
    known = KnownBlocks(bmap)
    assert known.slipperiness(6, 3, 5) == 0.98
    assert known.slipperiness(5, 3, 6) == 0.8
    assert known.slipperiness(5, 3, 5) == 0.6                               # the grid's floor
    assert known.slipperiness(15, 3, 15) == 0.6                             # not seen


def test_a_new_block_seen_is_in_the_way_of_what_was_asked_before():
    bmap = open_map()
    known = KnownBlocks(bmap)
    assert above_floor(known, 6, 5) == [] and known.floor(6, 6, 5, 5) == 4.0    # both kept now
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))
    assert above_floor(known, 6, 5) == [(6, 4.0, 5, 7, 5.0, 6)]
    assert known.floor(6, 6, 5, 5) == 5.0
    assert known.floor(5, 6, 4, 6) is None
    assert (6, 4.0, 5, 7, 5.0, 6) in known.boxes(5, 6, 4, 6)


def test_a_block_gone_is_out_of_the_way_again():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))
    known = KnownBlocks(bmap)
    assert known.floor(6, 6, 5, 5) == 5.0 and above_floor(known, 6, 5)      # a floor a block up
    assert (6, 4.0, 5, 7, 5.0, 6) in known.boxes(6, 6, 5, 5)
    bmap.observe(*FEET, grid_with({}))
    assert known.floor(6, 6, 5, 5) == 4.0
    assert above_floor(known, 6, 5) == []
    assert (6, 4.0, 5, 7, 5.0, 6) not in known.boxes(6, 6, 5, 5)


def test_a_column_learned_blocked_is_in_the_way_of_what_was_asked_before():
    bmap = open_map()
    known = KnownBlocks(bmap)
    assert known.floor(8, 9, 8, 9) == 4.0 and above_floor(known, 9, 9) == []
    bmap.mark_blocked(9.5, 9.5)        # walked into, though never seen (only the map's version moves)
    assert known.floor(8, 9, 8, 9) is None
    assert above_floor(known, 9, 9)


def test_a_block_changed_for_another_that_also_blocks_is_read_again():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))
    known = KnownBlocks(bmap)
    assert above_floor(known, 6, 5) == [(6, 4.0, 5, 7, 5.0, 6)]
    version = bmap.version
    bmap.observe(*FEET, grid_with({(1, 0, 0): "fence"}))
    assert bmap.version == version           # the column stays blocked; only what blocks it changed
    post = above_floor(known, 6, 5)
    assert post and all(6 < x0 and x1 < 7 for x0, _, _, x1, _, _ in post)


def test_a_floor_block_changed_is_read_again():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({}))
    known = KnownBlocks(bmap)
    assert known.slipperiness(6, 3, 5) == 0.6 and known.column(6, 5)[1] == 4.0
    bmap.observe(*FEET, grid_with({(1, -1, 0): "ice"}))     # only the layer under the feet changed
    assert known.slipperiness(6, 3, 5) == 0.98
    bmap.observe(*FEET, grid_with({(1, -1, 0): "stone_slab"}))
    assert known.column(6, 5)[1] == 3.5


def test_a_block_changed_at_head_height_only_is_read_again():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 1, 0): "stone"}))
    known = KnownBlocks(bmap)
    assert above_floor(known, 6, 5) == [(6, 5.0, 5, 7, 6.0, 6)]
    bmap.observe(*FEET, grid_with({(1, 1, 0): "fence"}))    # the column stays blocked
    post = above_floor(known, 6, 5)
    assert post and all(6 < x0 and x1 < 7 for x0, _, _, x1, _, _ in post)


def test_a_change_forgets_the_regions_that_hold_the_column_and_keeps_the_rest():
    bmap = open_map()
    known = KnownBlocks(bmap)
    near, far = known.boxes(6, 7, 5, 6), known.boxes(12, 13, 12, 13)      # asked of boxes only
    far_floor = known.floor(12, 13, 12, 13)
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))                   # column (6, 5) is now a wall
    assert (6, 4.0, 5, 7, 5.0, 6) in known.boxes(6, 7, 5, 6) and (6, 4.0, 5, 7, 5.0, 6) not in near
    assert known.floor(6, 7, 5, 6) is None
    assert known.boxes(12, 13, 12, 13) is far and known.floor(12, 13, 12, 13) == far_floor == 4.0
