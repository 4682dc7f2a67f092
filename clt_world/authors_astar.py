"""The authors' A* on the coarse maze (their ``makePath``), to walk the routes their agent walked.

Their search is not a shortest-path search, and what makes its routes differ is kept here:

- a point (x, z) is the node (row, col) = (round((z - zmin) / dz - 0.5), round((x - xmin) / dx - 0.5)),
  rounded half to even, with the cell size rounded to 2 decimals (4.72 x 4.2); the start is the
  agent's position rounded to whole blocks first, as their observation loop rounded it;
- a blocked goal node gives way to the first free one of (r, c+1), (r+1, c), (r, c+2), (r+2, c),
  ... (r+4, c); when none is free the goal stays blocked (the start is never moved);
- every step costs 1 and the heuristic is the squared distance in nodes, which overestimates, so
  the search runs greedily towards the goal and its paths can be longer than the shortest;
- the open list is a binary heap ordered by f alone (ties fall where ``heapq`` leaves them); the
  neighbours of a node are tried west, east, north, south; a neighbour is skipped when its node
  has been popped before or an open entry of its node has a smaller g (an equal g is pushed
  again), and a popped entry is expanded even when its node was popped before;
- after rows x cols / 2 pops it gives up with the path to the last node popped; when the open list
  runs out, there is no path (an empty list).

Where their code would index outside the grid (a point on the town's very edge) the node is kept
on the grid instead. Waypoints are node centres rounded to whole blocks, as their agent walked.
"""

from __future__ import annotations

import heapq
import math
from collections import defaultdict

from clt_world.maze import Cell, Maze

Point = tuple[float, float]

#: Free nodes tried, east and south in turn, for a blocked goal.
GOAL_SHIFTS = 4
#: Cell paths an AuthorsPathFinder keeps.
_KEPT_PATHS = 8192


class _Entry:
    """An open-list entry; compared by f alone, as the authors' Node was."""
    __slots__ = ("cell", "g", "f", "parent")

    def __init__(self, cell: Cell, g: int, f: int, parent: _Entry | None):
        self.cell, self.g, self.f, self.parent = cell, g, f, parent

    def __lt__(self, other: _Entry) -> bool:
        return self.f < other.f

    def cells(self) -> list[Cell]:
        out, e = [], self
        while e is not None:
            out.append(e.cell)
            e = e.parent
        return out[::-1]


class AuthorsPathFinder:
    """The authors' routes, with the interface of :class:`~clt_world.astar.PathFinder`."""

    def __init__(self, maze: Maze):
        self.maze = maze
        rows, cols = maze.shape
        e = maze.extent
        self._dx, self._dz = round((e.xmax - e.xmin) / cols, 2), round((e.zmax - e.zmin) / rows, 2)
        self._max_pops = rows * cols // 2
        self._paths: dict[tuple[Cell, Cell], tuple[Cell, ...]] = {}

    def node_of(self, x: float, z: float) -> Cell:
        rows, cols = self.maze.shape
        e = self.maze.extent
        col = int(round((x - e.xmin) / self._dx - 0.5))
        row = int(round((z - e.zmin) / self._dz - 0.5))
        return (min(max(row, 0), rows - 1), min(max(col, 0), cols - 1))

    def centre(self, cell: Cell) -> Point:
        e = self.maze.extent
        return (float(round((cell[1] + 0.5) * self._dx + e.xmin)), float(round((cell[0] + 0.5) * self._dz + e.zmin)))

    def goal_node(self, goal: Cell) -> Cell:
        """``goal``, or the free node that stands in for it when it is blocked."""
        if self.maze.is_free(goal):
            return goal
        rows, cols = self.maze.shape
        r, c = goal
        for i in range(1, GOAL_SHIFTS + 1):
            for cell in ((r, c + i), (r + i, c)):
                if cell[0] < rows and cell[1] < cols and self.maze.is_free(cell):
                    return cell
        return goal

    def cell_path(self, start: Cell, goal: Cell) -> list[Cell]:
        """Their path from ``start`` to ``goal`` (see the module docstring): to the goal or the node
        standing in for it, to the last node popped when the search gave up, or empty."""
        key = (start, goal)
        path = self._paths.get(key)
        if path is None:
            if len(self._paths) >= _KEPT_PATHS:
                self._paths.clear()
            path = self._paths[key] = tuple(self._search(start, self.goal_node(goal)))
        return list(path)

    def _search(self, start: Cell, goal: Cell) -> list[Cell]:
        blocked = self.maze.blocked
        rows, cols = self.maze.shape
        gr, gc = goal
        heap = [_Entry(start, 0, 0, None)]
        open_g: dict[Cell, list[int]] = defaultdict(list)     # g of the open entries, per node
        open_g[start].append(0)
        closed: set[Cell] = set()
        pops, current = 0, heap[0]
        while heap:
            pops += 1
            if pops > self._max_pops:
                return current.cells()
            current = heapq.heappop(heap)
            open_g[current.cell].remove(current.g)
            closed.add(current.cell)
            if current.cell == goal:
                return current.cells()
            r, c = current.cell
            for cell in ((r, c - 1), (r, c + 1), (r - 1, c), (r + 1, c)):
                if not (0 <= cell[0] < rows and 0 <= cell[1] < cols) or blocked[cell] or cell in closed:
                    continue
                g = current.g + 1
                if any(other < g for other in open_g[cell]):
                    continue
                open_g[cell].append(g)
                heapq.heappush(heap, _Entry(cell, g, g + (cell[0] - gr) ** 2 + (cell[1] - gc) ** 2, current))
        return []

    def _cells(self, start: Point, goal: Point) -> list[Cell]:
        return self.cell_path(self.node_of(round(start[0]), round(start[1])), self.node_of(*goal))

    def path(self, start: Point, goal: Point) -> list[Point]:
        """Their waypoints (rounded node centres) from the agent at ``start`` to ``goal``, the
        start node first; empty when they found no path."""
        return [self.centre(c) for c in self._cells(start, goal)]

    def waypoints(self, start: Point, target: Point) -> list[Point]:
        """The points a leg heads for: their path without its start node (their agent made for the
        second node at once), ending at ``target`` itself when the path reached its node (as our
        legs do; their agent stopped at the node's centre). Empty when there is no path."""
        cells = self._cells(start, target)
        if not cells:
            return []
        goal = self.node_of(*target)
        pts = [self.centre(c) for c in cells[1:]]
        if cells[-1] == goal and self.maze.is_free(goal):
            pts = pts[:-1] + [target]
        return pts

    def reaches(self, start: Point, target: Point) -> bool:
        """Whether their search from ``start`` gets to the node of ``target`` (or the node standing
        in for it) rather than giving up short of it or finding no path."""
        cells = self._cells(start, target)
        return bool(cells) and cells[-1] == self.goal_node(self.node_of(*target))

    def distance(self, start: Point, goal: Point) -> float:
        """Walking distance in blocks along their path (node centre to centre); infinite without one."""
        pts = self.path(start, goal)
        if not pts:
            return math.inf
        return float(sum(abs(x1 - x0) + abs(z1 - z0) for (x0, z0), (x1, z1) in zip(pts, pts[1:])))
