"""One A* (clt_world.astar.astar) under the coarse maze's PathFinder and the block map's
BlockMap.path: every path they return is the one they returned before sharing it, ties included
(tests/data/astar_paths.json.gz, written by tests/astar_cases.py from the earlier code)."""

from __future__ import annotations

import gzip
import json

from astar_cases import GOLDEN, answers
from clt_world.astar import astar


def test_maze_and_block_map_paths_are_those_of_before(world):
    with gzip.open(GOLDEN, "rt", encoding="utf-8") as f:
        before = json.load(f)
    now = json.loads(json.dumps(answers(world)))
    assert len(now["maze"]) == len(before["maze"]) == 800
    assert len(now["blocks"]) == len(before["blocks"]) == 900
    assert [i for i, (a, b) in enumerate(zip(now["maze"], before["maze"])) if a != b] == []
    assert [i for i, (a, b) in enumerate(zip(now["blocks"], before["blocks"])) if a != b] == []
    assert 300 < sum(reached for _, reached in before["blocks"]) < 900     # both endings are covered


def test_ties_go_to_the_lower_h_then_to_the_first_pushed():
    # two ways from 0 to 3, both costing 3; nodes 1 and 2 tie at f = 3, node 1 pushed first
    graph = {0: ((1, 1.0), (2, 2.0)), 1: ((3, 2.0),), 2: ((3, 1.0),), 3: ()}
    h = {0: 3.0, 1: 2.0, 2: 1.0, 3: 0.0}.__getitem__
    assert astar(0, {3}, graph.__getitem__, h).path_to(3) == [0, 1, 3]
    assert astar(0, {3}, graph.__getitem__, h, prefer_low_h=True).path_to(3) == [0, 2, 3]
    assert astar(0, {9}, graph.__getitem__, h).found is None
