"""Walking from where the agent is to a target point, or teleporting there as walking would.

A leg is planned on the coarse maze (A*) across the town, and each of its pieces is checked on the
mission's block map (:mod:`harness.agent.local_map`: the maze and location rectangles as a prior,
overwritten by every ``block_obs`` seen). A piece that crosses a column known to be blocked (a
block drawn in a location, a fence across a street) is replaced by a block-level path; inside a
location the whole leg is planned at block level. The route is re-checked whenever the map
changes and re-planned when its next pieces are no longer clear. A target whose column is
blocked is stood in for by the nearest open column within 1.5 blocks; a target that cannot be
reached at all on what the agent knows ends the leg at the nearest reachable column
(``unreachable``) instead of spending the budget against a block.

Both motions follow the route with position feedback, a ``turn``/``move`` command per tick
(:mod:`harness.agent.controller`), through :mod:`harness.agent.motion`: ``continuous`` sends the
commands to the game; ``teleport`` gives them to a model of the walking body, shows the sightings
log and the block map what the walker would see at each tick, and jumps the body after the model
in ``tp`` hops, so it sees, stops, and spends game time and distance as walking would. When the
walker stalls anyway (pushing into a column its map says is open), that column is marked blocked
and it backs off and re-plans.

Under the authors' A* (``astar: authors``, :mod:`clt_world.authors_astar`) the coarse route
is theirs and every leg, inside a location as well, heads for each of its waypoints in turn (as
their agent walked), each piece still checked on the block map as above.

A leg ends when the target is reached, when a ``stop_when`` test says so (e.g. every item
looked for has been seen), when its game-time budget runs out, or after too many recoveries.
The nine exit markers end the mission when the agent comes within their tolerance, so legs other
than the final walk to an exit keep away from them, on the maze and on the block map.
"""

from __future__ import annotations

import logging
import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from clt_world import PathFinder, World
from clt_world.authors_astar import AuthorsPathFinder
from clt_world.maze import Maze
from clt_world.mission_terms import BLOCK_OBS
from harness.agent.body import WALK_BLOCKS_PER_TICK, Body
from harness.agent.controller import STOP, ControlGains, steer
from harness.agent.local_map import HALF_WIDTH, BlockMap, near_exits, open_columns
from harness.agent.motion import Marker, Motion
from harness.registry import MOTIONS

log = logging.getLogger(__name__)

Point = tuple[float, float]


@dataclass(frozen=True)
class NavigationSettings:
    motion: str = MOTIONS.builtins()[0]  # a registered motion (harness.agent.motion): continuous | teleport
    astar: str = "ours"                 # ours | authors: the coarse routes (see harness.config AgentConfig.astar)
    waypoint_tolerance: float = 1.0     # blocks, at the leg's final target
    pass_tolerance: float = 1.6         # blocks, at intermediate waypoints
    leg_ticks: int = 1200               # game ticks a leg may take at least (60 s)
    stall_ticks: int = 20               # window in which too little progress means stalled
    stall_distance: float = 0.35        # blocks of progress expected in that window
    max_recoveries: int = 6             # per leg, then the leg is abandoned
    ground_y: float = 4.0               # feet height for tp
    exit_margin: float = 0.5            # blocks kept between the agent and an exit's tolerance
    grid_name: str = BLOCK_OBS          # the mission's ObservationFromGrid, read to find detours
    gains: ControlGains = ControlGains()


class MoveHistory:
    """A leg's last ``window`` ticks of (ticks, x, z, commanded move), for telling a stall: the
    walker has been commanded forward all that while (a turn in place is not a stall) and has
    moved less than ``distance``. It counts the slow commands it holds, so a tick's check does
    not look at every entry."""

    SLOW = 0.3           # a commanded move below this is turning in place

    def __init__(self, window: int, distance: float):
        self.window, self.distance = window, distance
        self.entries: deque[tuple[int, float, float, float]] = deque()
        self.slow = 0

    def add(self, ticks: int, x: float, z: float, move: float) -> None:
        self.entries.append((ticks, x, z, move))
        self.slow += move < self.SLOW

    def clear(self) -> None:
        self.entries.clear()
        self.slow = 0

    def stalled(self, now: int) -> bool:
        entries = self.entries
        while len(entries) > 1 and now - entries[1][0] >= self.window:
            self.slow -= entries.popleft()[3] < self.SLOW
        if not entries or now - entries[0][0] < self.window or self.slow:
            return False
        _, x0, z0, _ = entries[0]
        _, x1, z1, _ = entries[-1]
        return math.hypot(x1 - x0, z1 - z0) < self.distance


@dataclass(frozen=True)
class LegResult:
    outcome: str      # reached | stopped | timeout | stuck | unreachable
    ticks: int
    recoveries: int = 0


def _exit_zone_maze(maze: Maze, exits: Sequence[tuple[float, float, float]], margin: float) -> Maze:
    """The maze with every cell that comes within an exit marker's tolerance (+margin) blocked."""
    blocked = maze.blocked.copy()
    for r, c in maze.free_cells:
        b = maze.cell_bounds((int(r), int(c)))
        for ex, ez, tol in exits:
            px, pz = min(max(ex, b.xmin), b.xmax), min(max(ez, b.zmin), b.zmax)
            if math.hypot(px - ex, pz - ez) < tol + margin:
                blocked[r, c] = True
                break
    return Maze(blocked, maze.extent)


ASTARS = ("ours", "authors")



class Navigator:
    """Plans a leg's route and follows it with position feedback, in the config's motion.
    ``markers``: the exit markers that end the mission, (x, y, z, tolerance) each; the routes
    keep clear of them but for the walk out."""

    def __init__(self, world: World, markers: Sequence[Marker],
                 settings: NavigationSettings = NavigationSettings()):
        self.world, self.settings = world, settings
        self.markers = tuple(markers)
        self.exits = tuple((x, z, tol) for x, _y, z, tol in self.markers)     # where they lie on the map
        if settings.astar not in ASTARS:
            raise ValueError(f"astar {settings.astar!r} is not one of {', '.join(ASTARS)}")
        self.authors_routes = settings.astar == "authors"
        finder = AuthorsPathFinder if self.authors_routes else PathFinder
        self.plain = AuthorsPathFinder(world.maze) if self.authors_routes else world.paths
        self.safe = finder(_exit_zone_maze(world.maze, self.exits, settings.exit_margin))
        self._rects = tuple(loc.rect for loc in world.town.all_locations)
        prior, x0, z0 = open_columns(world.maze, self._rects)
        self._prior = (prior, x0, z0, near_exits(prior.shape, x0, z0, self.exits, settings.exit_margin))

    # -- planning ------------------------------------------------------------------------
    def safe_point(self, x: float, z: float) -> Point:
        """(x, z) itself if it lies in a free cell away from the exits, else the nearest such cell's centre."""
        return self.safe.maze.snap(x, z)

    def waypoints(self, start: Point, target: Point, avoid_exits: bool = True) -> list[Point]:
        """The coarse waypoints of a leg from ``start`` to ``target`` (see the path finders'
        ``waypoints``); empty when the authors' search found no path."""
        return (self.safe if avoid_exits else self.plain).waypoints(start, target)

    def route_distance(self, a: Point, b: Point) -> float:
        return self.safe.distance(a, b)

    def nearest_exit(self, x: float, z: float) -> tuple[float, float, float]:
        return min(self.exits, key=lambda e: math.hypot(e[0] - x, e[1] - z))

    def block_map(self, body: Body) -> BlockMap:
        """The mission's block map, kept on its body and fed every observation from now on."""
        if body.block_map is None:
            prior, x0, z0, zone = self._prior
            grid = self.settings.grid_name
            bmap = BlockMap(prior, x0, z0, zone, self.settings.ground_y, *body.ranges.grid(grid, "the navigator"))

            def watch(obs) -> None:
                bmap.observe(obs.x, obs.y, obs.z, obs.grids.get(grid))

            watch(body.obs)
            body.watchers.append(watch)
            body.block_map = bmap
        return body.block_map

    def _same_location(self, a: Point, b: Point, margin: float = 3.0) -> bool:
        return any(r.contains(*a, margin) and r.contains(*b, margin) for r in self._rects)

    def route(self, bmap: BlockMap, start: Point, target: Point, avoid_exits: bool = True,
              lookahead: int = 6) -> tuple[list[Point], bool]:
        """(points, reachable): straight pieces, each clear on the block map, from ``start``
        towards ``target``; when the target cannot be reached they end as near it as can be.

        The coarse waypoints are pulled taut: from each point the route goes straight to the
        furthest of the next ``lookahead`` waypoints in clear sight; when none is, a block-level
        path leads to the waypoint after next (past what is in the way). Under the authors' A*
        every leg follows their waypoints one by one, as their agent did, and a route on which their
        search gave up short of the target is not reachable (the leg ends where it stops)."""
        complete = True
        if self.authors_routes:      # their agent walked every waypoint of every leg
            coarse, lookahead = self.waypoints(start, target, avoid_exits), 1
            complete = (self.safe if avoid_exits else self.plain).reaches(start, target)
            if not coarse:
                return [], False
        elif self._same_location(start, target):
            coarse = [target]
        else:
            coarse = self.waypoints(start, target, avoid_exits)
        out: list[Point] = []
        here, k = start, 0
        while k < len(coarse):
            j = next((j for j in range(min(len(coarse), k + lookahead) - 1, k - 1, -1)
                      if bmap.clear(here, coarse[j], avoid_exits)), None)
            if j is not None:
                out.append(coarse[j])
                here, k = coarse[j], j + 1
                continue
            m = min(len(coarse) - 1, k + 1)
            piece, ok = bmap.path(here, coarse[m], avoid_exits)
            if not ok:
                piece, ok = bmap.path(here, coarse[m], avoid_exits, margin=16)
            out += piece
            here = out[-1] if out else here
            if not ok:
                if m == len(coarse) - 1:
                    return out, False
                k = m + 1           # make for the waypoints after it instead
                continue
            k = m + 1
        return out, complete

    @staticmethod
    def _still_clear(bmap: BlockMap, here: Point, route: list[Point], i: int, avoid_exits: bool,
                     ahead: float = 8.0) -> bool:
        """Whether the next pieces of the route (those the agent can have seen change) are clear."""
        a, length = here, 0.0
        for b in route[i:]:
            if not bmap.clear(a, b, avoid_exits):
                return False
            length += math.dist(a, b)
            if length > ahead:
                return True
            a = b
        return True

    # -- acting --------------------------------------------------------------------------
    def walk_to(self, body: Body, target: Point, *, stop_when: Callable[[], bool] | None = None,
                max_ticks: int | None = None, avoid_exits: bool = True) -> LegResult:
        """Go to ``target``; observe all the while (the body reports every observation).

        ``max_ticks`` bounds the leg (a search passes what is left of its budget); without it a
        leg may take three times as long as walking its A* path would, and at least ``leg_ticks``.
        """
        body.wait_for_position()
        walk = self.motion(body)
        if max_ticks is not None:
            budget = max_ticks
        else:
            finder = self.safe if avoid_exits else self.plain
            walk_ticks = finder.distance(walk.position, target) / WALK_BLOCKS_PER_TICK
            budget = max(self.settings.leg_ticks, math.ceil(3 * walk_ticks) if math.isfinite(walk_ticks) else 0)
        try:
            return self._follow(walk, target, stop_when, budget, avoid_exits)
        finally:
            walk.finish()

    def motion(self, body: Body) -> Motion:
        """How the body goes: the registered motion ``settings.motion`` (walking on the game,
        teleporting after its walker's model, or a plugin's)."""
        mode = MOTIONS.get(self.settings.motion)
        return mode.start(body, self.block_map(body), self.markers, self.settings.ground_y,
                          self.settings.gains.turn_speed_degs)

    def _follow(self, walk: Motion, target: Point, stop_when, budget: int, avoid_exits: bool) -> LegResult:
        """The leg, a controller command per tick, in whichever motion."""
        s = self.settings
        bmap = self.block_map(walk.body)
        start_ticks = walk.ticks
        route, ok = self.route(bmap, walk.position, target, avoid_exits)
        version, i, recoveries = bmap.version, 0, 0
        history = MoveHistory(s.stall_ticks, s.stall_distance)
        while True:
            elapsed = walk.ticks - start_ticks
            if stop_when is not None and stop_when():
                walk.act(STOP)
                return LegResult("stopped", elapsed, recoveries)
            if elapsed >= budget:
                walk.act(STOP)
                return LegResult("timeout", elapsed, recoveries)
            x, z = walk.position
            if bmap.version != version:
                version = bmap.version
                if not self._still_clear(bmap, (x, z), route, i, avoid_exits):
                    route, ok = self.route(bmap, (x, z), target, avoid_exits)
                    i = 0
            if i >= len(route):
                walk.act(STOP)
                return LegResult("reached" if ok else "unreachable", walk.ticks - start_ticks, recoveries)
            final = i == len(route) - 1
            tx, tz = route[i]
            d = math.hypot(tx - x, tz - z)
            if final and d < s.waypoint_tolerance:
                i += 1
                continue
            if not final and (d < 0.5 or (d < s.pass_tolerance and bmap.clear((x, z), route[i + 1], avoid_exits))):
                i += 1
                continue
            if history.stalled(walk.ticks):
                recoveries += 1
                if recoveries > s.max_recoveries:
                    walk.act(STOP)
                    return LegResult("stuck", walk.ticks - start_ticks, recoveries)
                self._recover(walk, bmap, (tx, tz))
                history.clear()
                route, ok = self.route(bmap, walk.position, target, avoid_exits)
                version, i = bmap.version, 0
                continue
            cmd = steer(x, z, walk.yaw, tx, tz, final, s.gains, walk.tick_gap)
            history.add(walk.ticks, x, z, cmd.move)
            walk.act(cmd)

    def _recover(self, walk: Motion, bmap: BlockMap, goal: Point) -> None:
        """The walker pushes against something its map says is open: the column its front
        meets is marked blocked, and it backs off a little before re-planning."""
        x, z = walk.position
        d = math.hypot(goal[0] - x, goal[1] - z) or 1.0
        reach = HALF_WIDTH + 0.3
        ahead = (x + (goal[0] - x) / d * reach, z + (goal[1] - z) / d * reach)
        log.debug("stalled at (%.2f, %.2f) going to (%.2f, %.2f): column %s marked blocked", x, z, *goal,
                  (math.floor(ahead[0]), math.floor(ahead[1])))
        if (math.floor(ahead[0]), math.floor(ahead[1])) != (math.floor(x), math.floor(z)):
            bmap.mark_blocked(*ahead)
        walk.hold(["move -1", "turn 0", "strafe 0"], 6)
        walk.act(STOP)
