"""What the agent knows of the town at block resolution, and short paths through what it knows.

The coarse maze (cells of 4.72 x 4.2 blocks) knows the town's walls but not the blocks drawn
inside a location or a fence across a street. The :class:`BlockMap` of one mission starts from
what the agent is told: a column is open where its centre lies in a free maze cell or inside one
of the map's location rectangles (the places its search pattern walks through). Every
observation then overwrites the 7 x 7 columns of its ``block_obs`` grid (Malmo's Grid: x fastest,
then z, then y; here y = -1..1 relative to the feet) with what the agent sees: a column is
standable when the block at its feet is no higher than a step and nothing is at head height.
The agent plans and checks its moves on this map only, in both motion modes, so a teleport hop
crosses no column the walker would have found blocked.

Paths are A* over block columns inside a window around the leg, 8-connected with no corner cut,
smoothed to straight pieces that a body of half-width :data:`HALF_WIDTH` can follow. Pure apart
from numpy: block names in, world points out.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from itertools import compress
from operator import ne

import numpy as np

from clt_world.astar import astar
from clt_world.blocks import collision_top
from clt_world.maze import Maze
from clt_world.town import Rect

STEP_HEIGHT = 0.6       # a player walks up this much without jumping
BODY_HALF_WIDTH = 0.3   # the player's box is 0.6 wide
HALF_WIDTH = 0.4        # what planned pieces keep clear: the body with room for steering
_SQRT2 = math.sqrt(2.0)
_STEPS = ((1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0),
          (1, 1, _SQRT2), (1, -1, _SQRT2), (-1, 1, _SQRT2), (-1, -1, _SQRT2))

Point = tuple[float, float]


class _BlockTest(dict):
    """Block name -> whether it passes a test of its collision top, worked out once per name."""

    def __init__(self, test):
        super().__init__()
        self.test = test

    def __missing__(self, name: str) -> bool:
        ok = self[name] = self.test(collision_top(name) if name else 0.0)
        return ok


_FEET_OK = _BlockTest(lambda top: top <= STEP_HEIGHT)   # walked over, or stepped up on
_HEAD_OK = _BlockTest(lambda top: top == 0.0)           # nothing to bump into


def walkable(at_feet: str, at_head: str) -> bool:
    """Whether the agent can stand in a column with these blocks at its feet and at head height."""
    return _FEET_OK[at_feet] and _HEAD_OK[at_head]


def check_grid(grid: Sequence[str], gmin: tuple[int, int, int], gmax: tuple[int, int, int]) -> None:
    """A grid of ``gmin``..``gmax`` (bounds inclusive) that holds the feet and head levels, or ValueError."""
    size = (gmax[0] - gmin[0] + 1) * (gmax[1] - gmin[1] + 1) * (gmax[2] - gmin[2] + 1)
    if len(grid) != size or not gmin[1] <= 0 < gmax[1]:
        raise ValueError(f"a grid of {len(grid)} blocks does not match {gmin}..{gmax} with feet and head levels")


def standable(grid: Sequence[str], gmin: tuple[int, int, int], gmax: tuple[int, int, int]) -> np.ndarray:
    """Boolean [dz, dx] over the grid's columns: True where the agent can stand at its feet level."""
    check_grid(grid, gmin, gmax)
    nx, nz = gmax[0] - gmin[0] + 1, gmax[2] - gmin[2] + 1
    layer = nx * nz
    feet, head = -gmin[1] * layer, (1 - gmin[1]) * layer
    return np.array(list(map(walkable, grid[feet:feet + layer], grid[head:head + layer]))).reshape(nz, nx)


def open_columns(maze: Maze, open_rects: Sequence[Rect] = ()) -> tuple[np.ndarray, int, int]:
    """(open [z, x], x0, z0): the columns whose centre lies in a free maze cell or in one of
    ``open_rects`` (bounds inclusive), over the maze's extent; x0, z0 is column [0, 0]."""
    e = maze.extent
    x0, z0 = math.floor(e.xmin), math.floor(e.zmin)
    xs = np.arange(x0, math.ceil(e.xmax)) + 0.5
    zs = np.arange(z0, math.ceil(e.zmax)) + 0.5
    dx, dz = maze.cell_size
    rows, cols = maze.shape
    col = np.clip(np.floor((xs - e.xmin) / dx).astype(int), 0, cols - 1)
    row = np.clip(np.floor((zs - e.zmin) / dz).astype(int), 0, rows - 1)
    free = ~maze.blocked[np.ix_(row, col)]
    for r in open_rects:
        free[np.ix_((zs - 0.5 >= r.zmin) & (zs - 0.5 <= r.zmax), (xs - 0.5 >= r.xmin) & (xs - 0.5 <= r.xmax))] = True
    return free, x0, z0


def near_exits(shape: tuple[int, int], x0: int, z0: int, exits: Sequence[tuple[float, float, float]],
               margin: float) -> np.ndarray:
    """Boolean [z, x]: columns some point of which comes within an exit's tolerance (+margin)."""
    nz, nx = shape
    xs, zs = np.arange(nx) + x0, np.arange(nz) + z0
    zone = np.zeros(shape, dtype=bool)
    for ex, ez, tol in exits:
        px = np.clip(ex, xs, xs + 1.0)
        pz = np.clip(ez, zs, zs + 1.0)
        zone |= np.hypot(px[None, :] - ex, pz[:, None] - ez) < tol + margin
    return zone


def _meets(ax: float, az: float, dx: float, dz: float, x0: float, z0: float, x1: float, z1: float) -> bool:
    """Whether the segment a + t (dx, dz), t in [0, 1], meets the open box (x0, x1) x (z0, z1)."""
    lo, hi = 0.0, 1.0
    for p, d, low, high in ((ax, dx, x0, x1), (az, dz, z0, z1)):
        if abs(d) < 1e-12:
            if not low < p < high:
                return False
            continue
        t0, t1 = (low - p) / d, (high - p) / d
        if t0 > t1:
            t0, t1 = t1, t0
        lo, hi = max(lo, t0), min(hi, t1)
        if lo >= hi:
            return False
    return True


class BlockMap:
    """One mission's knowledge of the block columns: open, blocked, or not yet seen (the prior)."""

    def __init__(self, prior: np.ndarray, x0: int, z0: int, exit_zone: np.ndarray, ground_y: float,
                 gmin: tuple[int, int, int], gmax: tuple[int, int, int]):
        self.nz, self.nx = prior.shape
        self.x0, self.z0 = x0, z0
        self.ground_y = math.floor(ground_y)
        self.gmin, self.gmax = gmin, gmax
        self._grid_nx, self._grid_nz = gmax[0] - gmin[0] + 1, gmax[2] - gmin[2] + 1   # block_obs columns
        # flat row-major bytes: 1 = the agent may walk there; with the exit zones taken out
        self.open = bytearray(prior.astype(np.uint8).tobytes())
        zone = exit_zone.ravel()
        self.safe = bytearray((prior.ravel() & ~zone).astype(np.uint8).tobytes())
        self._zone = bytes(zone.astype(np.uint8).tobytes())
        self.learned: set[int] = set()   # columns found blocked by walking into them
        #: per column seen from the ground, the blocks under the feet, at the feet and at head
        #: height (None: not seen; under the feet, also None when the grid does not reach down),
        #: compared a row at a time: a walker's window moves by a row or a column
        self.seen: list[tuple[str | None, str, str] | None] = [None] * (self.nx * self.nz)
        self.version = 0         # bumped whenever a column changes from what was assumed
        #: the columns changed, in order (an index each time): so that what was worked out from
        #: the map can be forgotten where it changed only
        self.changes: list[int] = []
        self._last: tuple[int, int, tuple[str, ...]] | None = None

    # -- knowledge -----------------------------------------------------------------------------
    def index(self, x: float, z: float) -> int | None:
        c, r = math.floor(x) - self.x0, math.floor(z) - self.z0
        return r * self.nx + c if 0 <= r < self.nz and 0 <= c < self.nx else None

    def passable(self, i: int | None, avoid_exits: bool = True) -> bool:
        return i is not None and bool((self.safe if avoid_exits else self.open)[i])

    def set_column(self, i: int, is_open: bool) -> None:
        if self.open[i] != is_open:
            self.open[i] = is_open
            self.safe[i] = is_open and not self._zone[i]
            self.version += 1
            self.changes.append(i)

    def observe(self, x: float | None, y: float | None, z: float | None, grid: Sequence[str] | None) -> None:
        """Take in one observation's ``block_obs`` (only from the ground: the grid is relative to
        the feet)."""
        if grid is None or x is None or y is None or z is None or math.floor(y) != self.ground_y:
            return
        fx, fz = math.floor(x), math.floor(z)
        key = (fx, fz, tuple(grid))
        if key == self._last:
            return
        self._last = key
        names = key[2]
        nx, nz = self._grid_nx, self._grid_nz
        layer = nx * nz
        check_grid(names, self.gmin, self.gmax)
        c0 = fx + self.gmin[0] - self.x0
        lo, hi = max(0, -c0), min(nx, self.nx - c0)      # the grid's columns that lie on the map
        feet, head = -self.gmin[1] * layer, (1 - self.gmin[1]) * layer
        # the grid's columns as (under the feet, at the feet, at head height), x fastest, then z
        columns = list(zip(names[feet - layer:feet], names[feet:feet + layer], names[head:head + layer])) \
            if self.gmin[1] < 0 else None
        seen, learned = self.seen, self.learned
        for dz in range(nz):
            r = fz + dz + self.gmin[2] - self.z0
            if not 0 <= r < self.nz or lo >= hi:
                continue
            a, b, g = r * self.nx + c0 + lo, r * self.nx + c0 + hi, dz * nx
            was = seen[a:b]
            if columns is not None:
                row = columns[g + lo:g + hi]
            else:        # what is under the feet stays as it was (unknown)
                row = [(None if w is None else w[0], f, h)
                       for w, f, h in zip(was, names[feet + g + lo:feet + g + hi], names[head + g + lo:head + g + hi])]
            if was == row:
                continue     # as seen before: so is whether they can be walked (set then, or learned)
            changed = list(compress(range(a, b), map(ne, was, row)))
            self.changes.extend(changed)
            seen[a:b] = row
            for i in changed:            # learned blocks stay blocked
                _under, at_feet, at_head = seen[i]      # type: ignore[misc]
                ok = walkable(at_feet, at_head)
                if self.open[i] != ok and i not in learned:
                    self.set_column(i, ok)

    def seen_blocks(self, i: int) -> tuple[str | None, str, str] | None:
        """Column ``i``'s blocks under the feet (None if the grid does not reach down), at the feet
        and at head height, as last seen (None: never seen)."""
        return self.seen[i]

    def mark_blocked(self, x: float, z: float) -> None:
        """A column the agent found it could not walk into, whatever the grid said."""
        i = self.index(x, z)
        if i is not None:
            self.learned.add(i)
            self.set_column(i, False)

    # -- geometry ------------------------------------------------------------------------------
    def clear(self, a: Point, b: Point, avoid_exits: bool = True, half: float = HALF_WIDTH) -> bool:
        """Whether a body of half-width ``half`` moving straight from a to b stays on passable
        columns (those its body already overlaps at a aside: it is standing there). A column is
        crossed when the segment meets the column's square grown by ``half``."""
        grid = self.safe if avoid_exits else self.open
        (ax, az), (bx, bz) = a, b
        nx, nz, x0, z0 = self.nx, self.nz, self.x0, self.z0
        cx0, cx1 = math.floor(min(ax, bx) - half), math.floor(max(ax, bx) + half)
        cz0, cz1 = math.floor(min(az, bz) - half), math.floor(max(az, bz) + half)
        if x0 <= cx0 and cx1 < x0 + nx and z0 <= cz0 and cz1 < z0 + nz:
            # the usual case first: every column around the move open, row by row
            for r in range(cz0 - z0, cz1 - z0 + 1):
                lo, hi = r * nx + cx0 - x0, r * nx + cx1 - x0 + 1
                if grid.find(0, lo, hi) >= 0:
                    break
            else:
                return True
        here = None           # worked out at the first column that is not open
        dx, dz = bx - ax, bz - az
        for cz in range(cz0, cz1 + 1):
            r = cz - z0
            for cx in range(cx0, cx1 + 1):
                c = cx - x0
                i = r * nx + c if 0 <= r < nz and 0 <= c < nx else None
                if i is not None and grid[i]:
                    continue
                if here is None:
                    here = self.overlapped(a)
                if (cx, cz) in here:
                    continue
                if _meets(ax, az, dx, dz, cx - half, cz - half, cx + 1 + half, cz + 1 + half):
                    return False
        return True

    def overlapped(self, at: Point) -> set[tuple[int, int]]:
        """The columns (world x, z) the player's body overlaps, standing at ``at``: on the map or off it."""
        h = BODY_HALF_WIDTH
        return {(math.floor(at[0] + sx), math.floor(at[1] + sz)) for sx in (-h, h) for sz in (-h, h)}

    def centre(self, i: int) -> Point:
        return (self.x0 + i % self.nx + 0.5, self.z0 + i // self.nx + 0.5)

    def path(self, start: Point, goal: Point, avoid_exits: bool = True, margin: int = 6,
             reach: float = 1.5) -> tuple[list[Point], bool]:
        """(points, reached): straight pieces from ``start`` towards ``goal`` inside a window
        ``margin`` columns around the two. When the goal's column is blocked the nearest
        passable column within ``reach`` of it stands in for it; when none can be reached the
        path leads to the reachable column nearest to the goal and ``reached`` is False."""
        grid = self.safe if avoid_exits else self.open
        s, g = self.index(*start), self.index(*goal)
        if s is None:
            return [], False
        if not grid[s]:     # the agent shares its column with a thin obstacle: start from its open side
            near = (self.index(*column) for column in self.overlapped(start))
            s = min((i for i in near if i is not None and grid[i]),
                    key=lambda i: (math.dist(self.centre(i), start), i), default=s)
        nx = self.nx
        sr, sc = divmod(s, nx)
        gx, gz = math.floor(goal[0]) - self.x0, math.floor(goal[1]) - self.z0
        r0, r1 = max(0, min(sr, gz) - margin), min(self.nz - 1, max(sr, gz) + margin)
        c0, c1 = max(0, min(sc, gx) - margin), min(nx - 1, max(sc, gx) + margin)
        targets = self._goal_columns(goal, g, grid, reach)
        tr, tc = divmod(targets[0], nx) if targets else (gz, gx)

        def h(i: int) -> float:
            r, c = divmod(i, nx)
            dr, dc = abs(r - tr), abs(c - tc)
            return max(dr, dc) + (_SQRT2 - 1.0) * min(dr, dc)

        def neighbours(i: int) -> Iterator[tuple[int, float]]:
            """The 8 neighbours in the window; a diagonal step only past two open sides."""
            r, c = divmod(i, nx)
            for dr, dc, cost in _STEPS:
                rr, cc = r + dr, c + dc
                if not (r0 <= rr <= r1 and c0 <= cc <= c1):
                    continue
                j = rr * nx + cc
                if not grid[j] or (dr and dc and not (grid[rr * nx + c] and grid[r * nx + cc])):
                    continue
                yield j, cost

        search = astar(s, set(targets), neighbours, h)
        reached = search.found is not None
        found = search.found if reached else min(search.best, key=lambda i: (math.dist(self.centre(i), goal), i))
        cells = search.path_to(found)
        # from the start column's centre on: smoothing drops it where the body can go straight
        points = [self.centre(i) for i in cells]
        if reached and found == g:
            # end on the goal itself where a body can stand there, else on its column's centre
            before = points[-2] if len(points) > 1 else start
            if not points:
                points = [goal]
            elif self.clear(before, goal, avoid_exits, half=BODY_HALF_WIDTH):
                points[-1] = goal
        return self.smooth(start, points, avoid_exits), reached

    def _goal_columns(self, goal: Point, g: int | None, grid: bytearray, reach: float) -> list[int]:
        if g is not None and grid[g]:
            return [g]
        fx, fz = math.floor(goal[0]), math.floor(goal[1])
        span = math.ceil(reach)
        near = []
        for dz in range(-span, span + 1):
            for dx in range(-span, span + 1):
                i = self.index(fx + dx, fz + dz)
                if i is not None and grid[i]:
                    d = math.dist(self.centre(i), goal)
                    if d <= reach:
                        near.append((d, i))
        return [i for _, i in sorted(near)]

    def smooth(self, start: Point, points: list[Point], avoid_exits: bool = True, lookahead: int = 10) -> list[Point]:
        """Drop the points a straight piece can skip (line of sight on the map)."""
        out: list[Point] = []
        here, k = start, 0
        while k < len(points):
            j = min(len(points) - 1, k + lookahead)
            while j > k and not self.clear(here, points[j], avoid_exits):
                j -= 1
            out.append(points[j])
            here, k = points[j], j + 1
        return out
