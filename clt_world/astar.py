"""A* on the coarse maze: 4-connected shortest paths returned as world-coordinate waypoints.

Costs are world distances (a step east or west costs the cell width 4.72, north or south the
cell height 4.2), with the Manhattan distance in blocks as the heuristic, which is admissible
and consistent, so the paths are optimal. Unlike the authors' A* (unit steps, a squared-distance
heuristic that is not admissible, and a silent partial path when it gives up: kept, for their
routes, in :mod:`clt_world.authors_astar`), an unreachable goal is an error, raised before
any search when the two cells lie in different components.

The neighbour table and the connected components are computed once per maze; a query is then a
plain heap-based A* over integer cell ids (:func:`astar`, which the agent's block map searches with
too), and its answer is kept (a trial asks for the same few legs, between entrances, search points
and exits, again and again).
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Collection, Iterable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from clt_world.maze import Cell, Maze


class Unreachable(ValueError):
    """No path exists between two points of the maze."""


@dataclass(frozen=True)
class Search:
    """What an :func:`astar` search found: the goal node reached (None: none), and the cost and
    parent of every node it reached."""
    found: int | None
    best: dict[int, float]
    parent: dict[int, int]

    def path_to(self, node: int) -> list[int]:
        """The nodes from the start to ``node`` (a reached one), both included."""
        out = [node]
        while self.parent[out[-1]] != out[-1]:
            out.append(self.parent[out[-1]])
        out.reverse()
        return out


def astar(start: int, goals: Collection[int], neighbours: Callable[[int], Iterable[tuple[int, float]]],
          h: Callable[[int], float], *, prefer_low_h: bool = False) -> Search:
    """A* over integer nodes: ``neighbours(i)`` gives (node, step cost) pairs, ``h`` the heuristic.

    Ties of f are broken by the lower h first when ``prefer_low_h``, then by the order nodes were
    pushed (first pushed, first popped), so a search is deterministic. A node is re-expanded when
    a stale heap entry of it pops (no closed set); a cost counts as lower only by more than 1e-9.
    """
    best = {start: 0.0}
    parent = {start: start}
    h0 = h(start)
    heap = [(h0, h0 if prefer_low_h else 0.0, 0, start)]
    counter = 0
    while heap:
        _, _, _, i = heapq.heappop(heap)
        if i in goals:
            return Search(i, best, parent)
        gi = best[i]
        for j, cost in neighbours(i):
            gj = gi + cost
            if gj < best.get(j, float("inf")) - 1e-9:
                best[j] = gj
                parent[j] = i
                counter += 1
                hj = h(j)
                heapq.heappush(heap, (gj + hj, hj if prefer_low_h else 0.0, counter, j))
    return Search(None, best, parent)


#: Cell paths a PathFinder keeps (each a few dozen cells).
_KEPT_PATHS = 8192


class PathFinder:
    def __init__(self, maze: Maze):
        self.maze = maze
        self._paths: dict[tuple[Cell, Cell], tuple[Cell, ...]] = {}
        rows, cols = maze.shape
        self._cols = cols
        self._dx, self._dz = maze.cell_size
        free = ~maze.blocked
        neighbours: list[tuple[tuple[int, float], ...]] = []
        for r in range(rows):
            for c in range(cols):
                if not free[r, c]:
                    neighbours.append(())
                    continue
                out = []
                for dr, dc, cost in ((-1, 0, self._dz), (1, 0, self._dz), (0, -1, self._dx), (0, 1, self._dx)):
                    rr, cc = r + dr, c + dc
                    if 0 <= rr < rows and 0 <= cc < cols and free[rr, cc]:
                        out.append((rr * cols + cc, cost))
                neighbours.append(tuple(out))
        self._neighbours = tuple(neighbours)

    @cached_property
    def components(self) -> np.ndarray:
        """Component label per cell (0 = blocked), so unreachable goals are known at once."""
        from scipy import ndimage

        labels, _ = ndimage.label(~self.maze.blocked)  # 4-connectivity by default
        return labels

    def cell_path(self, start: Cell, goal: Cell) -> list[Cell]:
        """Optimal list of cells from ``start`` to ``goal`` (both free), inclusive."""
        key = (start, goal)
        path = self._paths.get(key)
        if path is None:
            if len(self._paths) >= _KEPT_PATHS:
                self._paths.clear()
            path = self._paths[key] = tuple(self._search(start, goal))
        return list(path)

    def _search(self, start: Cell, goal: Cell) -> list[Cell]:
        maze = self.maze
        for name, cell in (("start", start), ("goal", goal)):
            if not maze.is_free(cell):
                raise Unreachable(f"{name} cell {cell} is blocked")
        if self.components[start] != self.components[goal]:
            raise Unreachable(f"no path from cell {start} to cell {goal}: they lie in different parts of the maze")
        cols, dx, dz = self._cols, self._dx, self._dz
        s, g = start[0] * cols + start[1], goal[0] * cols + goal[1]
        gr, gc = goal

        def h(i: int) -> float:
            return abs(i // cols - gr) * dz + abs(i % cols - gc) * dx

        found = astar(s, (g,), self._neighbours.__getitem__, h, prefer_low_h=True)
        if found.found is None:  # pragma: no cover - excluded by the component check
            raise Unreachable(f"no path from cell {start} to cell {goal}")
        return [(i // cols, i % cols) for i in found.path_to(g)]

    def path(self, start: tuple[float, float], goal: tuple[float, float]) -> list[tuple[float, float]]:
        """Waypoints (cell centres, world x, z) from the cell of ``start`` to the cell of ``goal``.

        A point in a blocked cell (or outside the town) is first moved to the nearest free cell,
        as the agent's position or a search point near a wall may be.
        """
        a = self.maze.nearest_free(*start)
        b = self.maze.nearest_free(*goal)
        return [self.maze.centre(c) for c in self.cell_path(a, b)]

    def waypoints(self, start: tuple[float, float], target: tuple[float, float]) -> list[tuple[float, float]]:
        """The points a leg heads for: cell centres from the agent's cell to the target's, ending at
        the target itself when it lies in a free cell. The first centre is dropped when the agent
        already stands in that cell: the straight line from anywhere in a cell to the next cell's
        centre stays inside the two."""
        maze = self.maze
        pts = self.path(start, target)
        if len(pts) > 1 and maze.cell_of(*start) == maze.cell_of(*pts[0]):
            pts = pts[1:]
        if maze.cell_of(*target) == maze.cell_of(*pts[-1]) and maze.is_free(maze.cell_of(*target)):
            pts[-1] = target
        return pts

    def distance(self, start: tuple[float, float], goal: tuple[float, float]) -> float:
        """Walking distance in blocks along the optimal cell path (centre to centre)."""
        pts = self.path(start, goal)
        return float(sum(abs(x1 - x0) + abs(z1 - z0) for (x0, z0), (x1, z1) in zip(pts, pts[1:])))
