"""What stops a teleporting run's walker: read from the block map, and kept only while the map
stays the same (a kept answer from before a change would let the walker through a new wall, or
stop it at one gone)."""

from __future__ import annotations

from harness.agent.motion import WalkerObstacles
from test_local_map import grid_with, open_map

FEET = (5.5, 4.0, 5.5)     # where the body stands when it sees the grids below; column (5, 5)


def test_unseen_columns_are_what_the_map_was_told():
    obstacles = WalkerObstacles(open_map(blocked={(2, 3)}))
    assert obstacles.in_the_way(4, 4) == ()
    assert obstacles.in_the_way(2, 3) == ((2, 3, 3.0, 4.0),)              # blocked: the whole column
    assert obstacles.in_the_way(-1, 0) == ((-1, 0, 0.0, 1.0),)            # off the map: blocked
    assert obstacles.clear(3, 4, 3, 4)
    assert not obstacles.clear(1, 2, 3, 3)


def test_seen_blocks_stop_the_walker_where_their_boxes_are():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone", (0, 0, 1): "carpet", (-1, 1, 0): "stone",
                                   (0, 0, -1): "fence"}))
    obstacles = WalkerObstacles(bmap)
    assert obstacles.in_the_way(6, 5) == ((6, 5, 7.0, 6.0),)       # at the feet
    assert obstacles.in_the_way(4, 5) == ((4, 5, 5.0, 6.0),)       # at head height
    assert obstacles.in_the_way(5, 6) == ()                         # a carpet is stepped onto
    fence = obstacles.in_the_way(5, 4)
    assert fence and all(5 < x0 and x1 < 6 for x0, _, x1, _ in fence)   # only its post, mid-column
    assert obstacles.clear(5, 5, 5, 6)
    assert not obstacles.clear(5, 6, 5, 5)


def test_a_new_block_seen_is_in_the_way_of_what_was_asked_before():
    bmap = open_map()
    obstacles = WalkerObstacles(bmap)
    assert obstacles.in_the_way(6, 5) == () and obstacles.clear(6, 6, 5, 5)    # both kept now
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))
    assert obstacles.in_the_way(6, 5) == ((6, 5, 7.0, 6.0),)
    assert not obstacles.clear(6, 6, 5, 5)
    assert not obstacles.clear(5, 6, 4, 6)


def test_a_block_gone_is_out_of_the_way_again():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))
    obstacles = WalkerObstacles(bmap)
    assert not obstacles.clear(6, 6, 5, 5) and obstacles.in_the_way(6, 5)
    bmap.observe(*FEET, grid_with({}))
    assert obstacles.clear(6, 6, 5, 5)
    assert obstacles.in_the_way(6, 5) == ()


def test_a_column_learned_blocked_is_in_the_way_of_what_was_asked_before():
    bmap = open_map()
    obstacles = WalkerObstacles(bmap)
    assert obstacles.clear(8, 9, 8, 9) and obstacles.in_the_way(9, 9) == ()
    bmap.mark_blocked(9.5, 9.5)        # walked into, though never seen (only the map's version moves)
    assert not obstacles.clear(8, 9, 8, 9)
    assert obstacles.in_the_way(9, 9) == ((9, 9, 10.0, 10.0),)


def test_a_block_changed_for_another_that_also_blocks_is_read_again():
    bmap = open_map()
    bmap.observe(*FEET, grid_with({(1, 0, 0): "stone"}))
    obstacles = WalkerObstacles(bmap)
    assert obstacles.in_the_way(6, 5) == ((6, 5, 7.0, 6.0),)
    version = bmap.version
    bmap.observe(*FEET, grid_with({(1, 0, 0): "fence"}))
    assert bmap.version == version           # the column stays blocked; only what blocks it changed
    post = obstacles.in_the_way(6, 5)
    assert post and all(6 < x0 and x1 < 7 for x0, _, x1, _ in post)
