"""The authors' A* (their makePath): the same routes as their procedure, valid, and never shorter
than ours between the same cells."""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from clt_world.astar import PathFinder
from clt_world.authors_astar import AuthorsPathFinder
from clt_world.maze import Maze
from clt_world.town import Rect
from harness.agent.navigation import NavigationSettings, Navigator


class Node:
    def __init__(self, parent, position):
        self.parent, self.position, self.g, self.f = parent, position, 0, 0

    def __lt__(self, other):
        return self.f < other.f


def their_make_path(maze: Maze, x0, z0, xF, zF):
    """Their procedure, re-derived from their code with plain lists: the start is the rounded
    agent position, (round(x/dx - 0.5), ...) nodes, a blocked goal moved east or south, unit steps,
    a squared-distance heuristic, neighbours (0,-1), (0,1), (-1,0), (1,0), closed and open lists
    searched by position, rows*cols//2 pops at most."""
    grid = np.where(maze.blocked, 1, 0)
    e = maze.extent
    rows, cols = grid.shape
    dx, dz = round((e.xmax - e.xmin) / cols, 2), round((e.zmax - e.zmin) / rows, 2)
    x0, z0 = round(x0), round(z0)
    start = (int(round((z0 - e.zmin) / dz - 0.5)), int(round((x0 - e.xmin) / dx - 0.5)))
    end = (int(round((zF - e.zmin) / dz - 0.5)), int(round((xF - e.xmin) / dx - 0.5)))
    if grid[end] == 1:
        free = lambda r, c: r < rows and c < cols and grid[(r, c)] == 0    # (theirs: an IndexError past the grid)
        for i in range(5):
            if free(end[0], end[1] + i):
                end = (end[0], end[1] + i)
                break
            if free(end[0] + i, end[1]):
                end = (end[0] + i, end[1])
                break

    def back(node):
        out = []
        while node is not None:
            out.append(node.position)
            node = node.parent
        return out[::-1]

    open_list, closed_list = [Node(None, start)], []
    iterations, current = 0, None
    while open_list:
        iterations += 1
        if iterations > rows * cols // 2:
            return back(current)
        current = heapq.heappop(open_list)
        closed_list.append(current)
        if current.position == end:
            return back(current)
        children = []
        for step in ((0, -1), (0, 1), (-1, 0), (1, 0)):
            p = (current.position[0] + step[0], current.position[1] + step[1])
            if p[0] > rows - 1 or p[0] < 0 or p[1] > cols - 1 or p[1] < 0 or grid[p[0]][p[1]] != 0:
                continue
            children.append(Node(current, p))
        for child in children:
            if [c for c in closed_list if c.position == child.position]:
                continue
            child.g = current.g + 1
            child.f = child.g + (child.position[0] - end[0]) ** 2 + (child.position[1] - end[1]) ** 2
            if [o for o in open_list if o.position == child.position and child.g > o.g]:
                continue
            heapq.heappush(open_list, child)
    return []


def cost(maze: Maze, cells) -> float:
    dx, dz = maze.cell_size
    return sum(dz if a[0] != b[0] else dx for a, b in zip(cells, cells[1:]))


def assert_valid(maze: Maze, cells):
    assert all(maze.is_free(c) for c in cells), "their path crosses a blocked cell"
    for p, q in zip(cells, cells[1:]):
        assert abs(p[0] - q[0]) + abs(p[1] - q[1]) == 1, "steps must be 4-connected"


def town_points(world):
    return [(loc.name, label, p) for loc in world.town.all_locations for label, p in loc.search_points()]


def test_entrance_routes_are_their_procedures(world):
    finder = AuthorsPathFinder(world.maze)
    entrances = [loc.entrance for loc in world.town.all_locations]
    pairs = [(a, b) for a in entrances for b in entrances if a != b]
    pairs += [((87.45, 666.5), (214.0, 673.0)),     # a start rounded into another node; a search that gives up
              ((30.5, 700.0), (150.5, 652.5)),
              ((111.0, 606.0), (141.0, 650.0)),       # on cell edges: round(k - 0.5) is k - 1 for odd k
              ((141.0, 650.0), (111.0, 606.0))]
    for a, b in pairs:
        cells = finder.cell_path(finder.node_of(round(a[0]), round(a[1])), finder.node_of(*b))
        assert cells == their_make_path(world.maze, *a, *b), (a, b)
        assert finder.path(a, b) == [finder.centre(c) for c in cells]


def test_a_blocked_goal_moves_as_theirs_did_and_the_start_stays():
    maze = Maze(np.array([[c == "#" for c in row] for row in (
        ".......",
        ".###...",
        ".#.##..",
        ".......",
    )]), Rect(0, 7 * 4.72, 0, 4 * 4.2))
    finder = AuthorsPathFinder(maze)
    # east first, then south, one node further each time
    assert [finder.goal_node(g) for g in ((1, 1), (2, 3), (1, 2), (0, 0))] == [(3, 1), (3, 3), (2, 2), (0, 0)]
    for goal in ((1, 1), (2, 3), (1, 2)):
        for start in ((0, 0), (3, 6), (2, 2), (1, 1)):          # (1, 1): a blocked start is searched from
            cells = finder.cell_path(start, goal)
            assert cells == their_make_path(maze, *maze.centre(start), *maze.centre(goal)), (start, goal)
            assert cells[0] == start and cells[-1] == finder.goal_node(goal)


@st.composite
def mazes_and_points(draw):
    rows, cols = draw(st.integers(2, 9)), draw(st.integers(2, 9))
    blocked = np.array(draw(st.lists(st.booleans(), min_size=rows * cols, max_size=rows * cols))).reshape(rows, cols)
    maze = Maze(blocked & np.array(draw(st.lists(st.booleans(), min_size=rows * cols, max_size=rows * cols)))
                .reshape(rows, cols), Rect(-7, -7 + cols * 4.72, 587, 587 + rows * 4.2))
    e = maze.extent
    point = st.tuples(st.floats(e.xmin + 1, e.xmax - 1), st.floats(e.zmin + 1, e.zmax - 1))
    return maze, draw(point), draw(point)


@settings(max_examples=400, deadline=None)
@given(mazes_and_points())
def test_random_mazes_route_as_their_procedure(case):
    maze, a, b = case
    finder = AuthorsPathFinder(maze)
    assert [finder.node_of(*p) for p in finder.path(a, b)] == their_make_path(maze, *a, *b)


def test_their_routes_are_valid_and_never_shorter_than_ours(world):
    theirs, ours = AuthorsPathFinder(world.maze), PathFinder(world.maze)
    points = [p for _, _, p in town_points(world)]
    longer = 0
    for a in points[::3]:
        for b in points[1::3]:
            s, g = ours.maze.nearest_free(*a), ours.maze.nearest_free(*b)
            cells = theirs.cell_path(s, g)
            assert_valid(world.maze, cells)
            assert cells[0] == s
            if cells[-1] != g:       # gave up: a partial path, valid but short of the goal
                continue
            shortest = cost(world.maze, ours.cell_path(s, g))
            assert cost(world.maze, cells) >= shortest - 1e-9
            longer += cost(world.maze, cells) > shortest + 1e-9
    assert longer > 0
    kitchen, house = world.town.location("kitchen").entrance, world.town.location("house").entrance
    s, g = ours.maze.cell_of(*kitchen), ours.maze.cell_of(*house)
    assert cost(world.maze, theirs.cell_path(s, g)) > cost(world.maze, ours.cell_path(s, g)) + 30


def test_the_navigator_walks_their_waypoints(world):
    nav = Navigator(world, [], NavigationSettings(astar="authors"))
    finder = AuthorsPathFinder(world.maze)
    start, target = (148.3, 648.6), world.town.location("house").entrance
    pts = nav.waypoints(start, target)
    their = finder.path(start, target)
    assert pts[:-1] == their[1:-1] and pts[-1] == target     # their start node dropped, ending at the target
    assert nav.route_distance(start, target) == finder.distance(start, target)
    with pytest.raises(ValueError, match="astar 'theirs' is not one of ours, authors"):
        Navigator(world, [], NavigationSettings(astar="theirs"))


def fresh_block_map(nav: Navigator):
    from clt_world.mission_terms import BLOCK_OBS_MAX, BLOCK_OBS_MIN
    from harness.agent.local_map import BlockMap

    prior, x0, z0, zone = nav._prior
    return BlockMap(prior, x0, z0, zone, 4.0, BLOCK_OBS_MIN, BLOCK_OBS_MAX)


def test_every_leg_heads_for_each_of_their_waypoints(world):
    nav, ours = Navigator(world, [], NavigationSettings(astar="authors")), Navigator(world, [])
    museum = world.town.location("museum")
    for start, target in ((world.town.location("kitchen").entrance, world.town.location("house").entrance),
                          (museum.entrance, museum.middle)):            # inside one location as well
        route, ok = nav.route(fresh_block_map(nav), start, target)
        waypoints = iter(route)      # each of theirs in turn (with block-level detours in between)
        assert ok and len(route) > 3 and all(p in waypoints for p in nav.waypoints(start, target))
        assert len(ours.route(fresh_block_map(ours), start, target)[0]) < len(route)    # ours: pulled taut


def test_a_leg_on_which_their_search_gives_up_is_not_reachable(world):
    nav = Navigator(world, [], NavigationSettings(astar="authors"))
    bmap = fresh_block_map(nav)
    museum, gas = world.town.location("museum").middle, world.town.location("gas station").entrance
    assert not nav.safe.reaches(museum, gas)                       # greedy into the museum's dead end
    route, ok = nav.route(bmap, museum, gas)
    assert not ok and route and math.dist(route[-1], gas) > 50     # the leg ends where their path stops
    house = world.town.location("house").entrance
    route, ok = nav.route(bmap, museum, house)
    assert ok and route[-1] == house
