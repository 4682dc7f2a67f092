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

``continuous`` motion follows the route with position feedback, observing every step; when it
stalls anyway, the column it was pushing into is marked blocked and it backs off and re-plans.
``teleport`` motion follows the same route in ``tp`` hops of ``teleport_hop`` blocks (so the
body lands on columns ``block_obs`` has shown), or longer, up to ``teleport_hop_seen``, as far as
the body stays on columns seen already (the last grid reaches 2.7-3.7 blocks ahead), each
checked clear for the body first and charged the game time and distance walking it takes
(:meth:`~harness.agent.body.Body.teleport`), so budgets run out where walking's would. Like the
walker, it turns for the next route point once within the pass tolerance, and stops within the
waypoint tolerance of the target; in and around locations it lands only where every item within
pickup reach has been in ``item_obs`` range, since walking there it would have seen them coming
(landing on an unseen item picks it up before any observation shows it).

Under the authors' A* (``astar: authors``, :mod:`harness.world.authors_astar`) the coarse route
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

from harness.agent.body import WALK_BLOCKS_PER_TICK, Body, wait_ticks
from harness.agent.controller import STOP, ControlGains, steer, stop_ticks
from harness.agent.local_map import BODY_HALF_WIDTH, HALF_WIDTH, BlockMap, near_exits, open_columns
from harness.world import PathFinder, World
from harness.world.authors_astar import AuthorsPathFinder
from harness.world.maze import Maze

log = logging.getLogger(__name__)

Point = tuple[float, float]


@dataclass(frozen=True)
class NavigationSettings:
    motion: str = "continuous"          # continuous | teleport
    astar: str = "ours"                 # ours | authors: the coarse routes (see harness.config AgentConfig.astar)
    waypoint_tolerance: float = 1.0     # blocks, at the leg's final target
    pass_tolerance: float = 1.6         # blocks, at intermediate waypoints
    leg_ticks: int = 1200               # game ticks a leg may take at least (60 s)
    stall_ticks: int = 20               # window in which too little progress means stalled
    stall_distance: float = 0.35        # blocks of progress expected in that window
    max_recoveries: int = 6             # per leg, then the leg is abandoned
    teleport_hop: float = 2.6           # blocks per tp: the body (0.6 wide) lands on columns block_obs showed
    teleport_hop_seen: float = 3.6      # blocks per tp where every column it crosses has been seen
    ground_y: float = 4.0               # feet height for tp
    exit_margin: float = 0.5            # blocks kept between the agent and an exit's tolerance
    grid_name: str = "block_obs"        # the mission's ObservationFromGrid, read to find detours
    gains: ControlGains = ControlGains()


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

#: Blocks around a location's rectangle in which a teleport lands only where it has seen the items.
NEAR_LOCATION = 3.0


class Navigator:
    def __init__(self, world: World, exits: Sequence[tuple[float, float, float]],
                 settings: NavigationSettings = NavigationSettings()):
        self.world, self.settings = world, settings
        self.exits = tuple(exits)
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
            bmap = BlockMap(prior, x0, z0, zone, self.settings.ground_y)
            grid = self.settings.grid_name

            def watch(obs) -> None:
                bmap.observe(obs.x, obs.y, obs.z, obs.grids.get(grid))

            watch(body.obs)
            body.watchers.append(watch)
            body.block_map = bmap
        return body.block_map

    def _in_location(self, a: Point) -> bool:
        """Whether ``a`` lies in a location's rectangle (of any map) or within NEAR_LOCATION of it."""
        return self.world.town.location_at(a[0], a[1], None, NEAR_LOCATION) is not None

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
        if max_ticks is not None:
            budget = max_ticks
        else:
            finder = self.safe if avoid_exits else self.plain
            walk_ticks = finder.distance(body.position, target) / WALK_BLOCKS_PER_TICK
            budget = max(self.settings.leg_ticks, math.ceil(3 * walk_ticks) if math.isfinite(walk_ticks) else 0)
        if self.settings.motion == "teleport":
            return self._hop_to(body, target, stop_when, budget, avoid_exits)
        return self._drive_to(body, target, stop_when, budget, avoid_exits)

    def _hop_to(self, body: Body, target: Point, stop_when, budget: int, avoid_exits: bool) -> LegResult:
        s = self.settings
        bmap = self.block_map(body)
        start_ticks = body.ticks
        route, ok = self.route(bmap, body.position, target, avoid_exits)
        version, i, replans, hops = bmap.version, 0, 0, 0
        while True:
            if stop_when is not None and stop_when():
                return LegResult("stopped", body.ticks - start_ticks, replans)
            if body.ticks - start_ticks >= budget:
                return LegResult("timeout", body.ticks - start_ticks, replans)
            if i >= len(route):
                if hops:
                    body.charge_ticks(stop_ticks(s.waypoint_tolerance, s.gains))
                return LegResult("reached" if ok else "unreachable", body.ticks - start_ticks, replans)
            here = body.position
            if i == len(route) - 1 and ok and math.dist(here, route[i]) < s.waypoint_tolerance:
                i += 1      # the walker's leg ends as soon as it is within the tolerance: so does this
                continue
            hop, last, checked = self._next_hop(bmap, here, route[i], i == len(route) - 1 and ok, avoid_exits)
            if hop is None:
                i += 1
                continue
            if not checked and not bmap.clear(here, hop, avoid_exits, half=BODY_HALF_WIDTH):
                replans += 1
                if replans > s.max_recoveries:
                    return LegResult("stuck", body.ticks - start_ticks, replans)
                route, ok = self.route(bmap, here, target, avoid_exits)
                version, i = bmap.version, 0
                continue
            body.teleport(hop[0], s.ground_y, hop[1], s.gains, from_rest=not hops)
            hops += 1
            if last:
                i += 1
            elif i < len(route) - 1 and math.dist(body.position, route[i]) < s.pass_tolerance \
                    and bmap.clear(body.position, route[i + 1], avoid_exits):
                i += 1          # on to the next point from here, as the walker turns this close
            if bmap.version != version:
                version = bmap.version
                if not self._still_clear(bmap, body.position, route, i, avoid_exits):
                    route, ok = self.route(bmap, body.position, target, avoid_exits)
                    i = 0

    def _next_hop(self, bmap: BlockMap, here: Point, q: Point, final: bool,
                  avoid_exits: bool) -> tuple[Point | None, bool, bool]:
        """(where the next hop towards ``q`` lands, whether that is as far as it goes, whether the
        hop has been checked clear for the body): at most ``teleport_hop`` blocks, or up to
        ``teleport_hop_seen`` as far as the body stays on columns seen already; a final target is
        stopped short by 0.9 of the tolerance, as the walker stops on entering it. None when there
        is nothing left to hop."""
        s = self.settings
        full = math.dist(here, q)
        d = full - 0.9 * s.waypoint_tolerance if final else full    # how far to hop, in all
        if d < 1e-3:
            return None, True, False

        def towards(length: float) -> Point:
            f = length / full
            return (here[0] + (q[0] - here[0]) * f, here[1] + (q[1] - here[1]) * f)

        length, checked = min(d, s.teleport_hop), False
        if d > s.teleport_hop:
            far = min(d, s.teleport_hop_seen)
            if bmap.clear(here, towards(far), avoid_exits, half=BODY_HALF_WIDTH, seen=True):
                length, checked = far, True
            else:       # as far as the body stays on the columns of the grid seen from here
                near = min(far, bmap.grid_reach(here, q))
                if length < near < far and bmap.clear(here, towards(near), avoid_exits, half=BODY_HALF_WIDTH,
                                                      seen=True):
                    length, checked = near, True
        # where items lie, land only where every item within pickup reach has been in view: the
        # walker sees each item coming before it walks over it (and picks it up)
        land = towards(length)
        while length > 0.5 and self._in_location(land) and not bmap.in_view_near(land):
            length -= 0.25
            land = towards(length)
        # (a shorter hop the same way crosses part of what was checked: clear as well)
        return land, length >= d - 1e-9, checked

    def _drive_to(self, body: Body, target: Point, stop_when, budget: int, avoid_exits: bool) -> LegResult:
        s = self.settings
        bmap = self.block_map(body)
        start_ticks = body.ticks
        route, ok = self.route(bmap, body.position, target, avoid_exits)
        version, i, recoveries = bmap.version, 0, 0
        history: deque[tuple[int, float, float, float]] = deque()  # (ticks, x, z, commanded move)
        while True:
            elapsed = body.ticks - start_ticks
            if stop_when is not None and stop_when():
                body.act(STOP.as_malmo())
                return LegResult("stopped", elapsed, recoveries)
            if elapsed >= budget:
                body.act(STOP.as_malmo())
                return LegResult("timeout", elapsed, recoveries)
            x, z = body.position
            if bmap.version != version:
                version = bmap.version
                if not self._still_clear(bmap, (x, z), route, i, avoid_exits):
                    route, ok = self.route(bmap, (x, z), target, avoid_exits)
                    i = 0
            if i >= len(route):
                body.act(STOP.as_malmo())
                return LegResult("reached" if ok else "unreachable", body.ticks - start_ticks, recoveries)
            final = i == len(route) - 1
            tx, tz = route[i]
            d = math.hypot(tx - x, tz - z)
            if final and d < s.waypoint_tolerance:
                i += 1
                continue
            if not final and (d < 0.5 or (d < s.pass_tolerance and bmap.clear((x, z), route[i + 1], avoid_exits))):
                i += 1
                continue
            if self._stalled(history, body.ticks):
                recoveries += 1
                if recoveries > s.max_recoveries:
                    body.act(STOP.as_malmo())
                    return LegResult("stuck", body.ticks - start_ticks, recoveries)
                self._recover(body, bmap, (tx, tz))
                history.clear()
                route, ok = self.route(bmap, body.position, target, avoid_exits)
                version, i = bmap.version, 0
                continue
            cmd = steer(x, z, body.yaw, tx, tz, final, s.gains, body.tick_gap)
            history.append((body.ticks, x, z, cmd.move))
            body.act(cmd.as_malmo())

    def _stalled(self, history: deque, now: int) -> bool:
        s = self.settings
        while len(history) > 1 and now - history[1][0] >= s.stall_ticks:
            history.popleft()
        if not history or now - history[0][0] < s.stall_ticks:
            return False
        if min(h[3] for h in history) < 0.3:   # turning in place is not a stall
            return False
        t0, x0, z0, _ = history[0]
        x1, z1 = history[-1][1], history[-1][2]
        return math.hypot(x1 - x0, z1 - z0) < s.stall_distance

    def _recover(self, body: Body, bmap: BlockMap, goal: Point) -> None:
        """The walker pushes against something its map says is open: the column its front
        meets is marked blocked, and it backs off a little before re-planning."""
        x, z = body.position
        d = math.hypot(goal[0] - x, goal[1] - z) or 1.0
        reach = HALF_WIDTH + 0.3
        ahead = (x + (goal[0] - x) / d * reach, z + (goal[1] - z) / d * reach)
        log.debug("stalled at (%.2f, %.2f) going to (%.2f, %.2f): column %s marked blocked", x, z, *goal,
                  (math.floor(ahead[0]), math.floor(ahead[1])))
        if (math.floor(ahead[0]), math.floor(ahead[1])) != (math.floor(x), math.floor(z)):
            bmap.mark_blocked(*ahead)
        self._hold(body, ["move -1", "turn 0", "strafe 0"], 6)
        body.act(STOP.as_malmo())

    @staticmethod
    def _hold(body: Body, commands: list[str], ticks: int) -> None:
        start = body.ticks
        body.act(commands)
        wait_ticks(body, ticks, since=start)
