"""A* paths are optimal, never cross a blocked cell, and unreachable goals are errors."""

from __future__ import annotations

import heapq
import random

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from clt_world.astar import PathFinder, Unreachable
from clt_world.maze import Maze
from clt_world.town import Rect


def maze_from(rows: list[str], cell: tuple[float, float] = (1.0, 1.0)) -> Maze:
    grid = np.array([[ch == "#" for ch in row] for row in rows])
    h, w = grid.shape
    return Maze(grid, Rect(0, w * cell[0], 0, h * cell[1]))


def dijkstra(maze: Maze, a, b) -> float:
    dx, dz = maze.cell_size
    dist = {a: 0.0}
    heap = [(0.0, a)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == b:
            return d
        if d > dist[(r, c)]:
            continue
        for dr, dc, cost in ((1, 0, dz), (-1, 0, dz), (0, 1, dx), (0, -1, dx)):
            n = (r + dr, c + dc)
            if 0 <= n[0] < maze.shape[0] and 0 <= n[1] < maze.shape[1] and maze.is_free(n):
                if d + cost < dist.get(n, float("inf")):
                    dist[n] = d + cost
                    heapq.heappush(heap, (d + cost, n))
    return float("inf")


def path_cost(maze: Maze, cells) -> float:
    dx, dz = maze.cell_size
    return sum(dz if a[0] != b[0] else dx for a, b in zip(cells, cells[1:]))


def assert_valid(maze: Maze, cells, a, b):
    assert cells[0] == a and cells[-1] == b
    for cell in cells:
        assert maze.is_free(cell), f"path crosses blocked cell {cell}"
    for p, q in zip(cells, cells[1:]):
        assert abs(p[0] - q[0]) + abs(p[1] - q[1]) == 1, "steps must be 4-connected"


def test_detour_around_a_wall_is_optimal():
    maze = maze_from([
        ".....",
        ".###.",
        ".#...",
        ".#.#.",
        "...#.",
    ])
    cells = PathFinder(maze).cell_path((2, 2), (4, 0))
    assert_valid(maze, cells, (2, 2), (4, 0))
    assert len(cells) == 5 and path_cost(maze, cells) == dijkstra(maze, (2, 2), (4, 0))


def test_non_square_cells_prefer_the_cheaper_axis():
    # Two equally long (in cells) routes; with wide cells the one with fewer x steps wins.
    maze = maze_from([
        "...",
        ".#.",
        "...",
    ], cell=(10.0, 1.0))
    cells = PathFinder(maze).cell_path((0, 0), (2, 2))
    assert path_cost(maze, cells) == pytest.approx(2 * 10 + 2 * 1)


def test_unreachable_goal_is_an_error_not_a_hang():
    maze = maze_from([
        "..#..",
        "..#..",
        "#####",
        ".....",
    ])
    finder = PathFinder(maze)
    with pytest.raises(Unreachable, match="different parts"):
        finder.cell_path((0, 0), (3, 4))
    with pytest.raises(Unreachable, match="blocked"):
        finder.cell_path((0, 0), (2, 2))


def test_world_points_are_snapped_to_free_cells():
    maze = maze_from([
        "....",
        ".##.",
        "....",
    ])
    pts = PathFinder(maze).path((1.5, 1.5), (3.5, 2.5))  # start inside the wall
    assert all(maze.is_free(maze.cell_of(x, z)) for x, z in pts)
    assert pts[-1] == (3.5, 2.5)


@st.composite
def random_mazes(draw):
    h = draw(st.integers(2, 9))
    w = draw(st.integers(2, 9))
    bits = draw(st.lists(st.booleans(), min_size=h * w, max_size=h * w))
    grid = [["#" if bits[r * w + c] and draw(st.booleans()) else "." for c in range(w)] for r in range(h)]
    cw = draw(st.sampled_from([1.0, 4.72]))
    return maze_from(["".join(r) for r in grid], cell=(cw, 4.2))


@settings(max_examples=300, deadline=None)
@given(random_mazes(), st.randoms(use_true_random=False))
def test_random_mazes_match_dijkstra(maze, rnd):
    free = [tuple(map(int, c)) for c in maze.free_cells]
    if not free:
        return
    a, b = rnd.choice(free), rnd.choice(free)
    finder = PathFinder(maze)
    best = dijkstra(maze, a, b)
    if best == float("inf"):
        with pytest.raises(Unreachable):
            finder.cell_path(a, b)
    else:
        cells = finder.cell_path(a, b)
        assert_valid(maze, cells, a, b)
        assert path_cost(maze, cells) == pytest.approx(best)
        cells.append((-1, -1))                          # the caller's list is its own:
        assert finder.cell_path(a, b) == cells[:-1]     # asked again, the kept path is the same


def test_town_maze_paths(world):
    finder = world.paths
    rng = random.Random(3)
    free = [tuple(map(int, c)) for c in world.maze.free_cells]
    for _ in range(200):
        a, b = rng.choice(free), rng.choice(free)
        cells = finder.cell_path(a, b)
        assert_valid(world.maze, cells, a, b)
        assert path_cost(world.maze, cells) == pytest.approx(dijkstra(world.maze, a, b))


def test_every_location_entrance_is_reachable_from_every_other(world):
    locs = world.town.all_locations
    for a in locs:
        for b in locs:
            pts = world.paths.path(a.entrance, b.entrance)
            assert world.maze.cell_of(*pts[-1]) == world.maze.cell_of(*b.entrance)
