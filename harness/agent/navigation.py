"""Walking from where the agent is to a target point: A* waypoints driven by the controller.

A leg is planned on the coarse maze (A* from [A]) and followed waypoint by waypoint with
position feedback, observing every step. When progress stalls (a block drawn in the way, a fence
across a street) the agent looks at the blocks it sees (``block_obs``) for a detour at block
resolution (:mod:`harness.agent.local_map`); without one it jumps forward (a one-block obstacle
can be climbed), or backs off and side-steps, and then re-plans from where it is. A leg ends when
the target is reached, when a ``stop_when`` test says so (e.g. every item looked for has been
seen), when its game-time budget runs out, or after too many recoveries.

The nine exit markers end the mission when the agent comes within their tolerance, so legs other
than the final walk to an exit are planned on a maze where the cells near the markers count as
blocked. ``teleport`` motion replaces walking with ``tp`` hops of at most ``teleport_hop`` blocks
along the same waypoints, observing after each hop, for quick sweeps.
"""

from __future__ import annotations

import logging
import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from harness.agent.body import Body, TickWindow, wait_ticks
from harness.agent.controller import STOP, ControlGains, steer
from harness.agent.local_map import detour
from harness.world import PathFinder, World
from harness.world.maze import Maze

log = logging.getLogger(__name__)

Point = tuple[float, float]
WALK_BLOCKS_PER_TICK = 0.2159   # Minecraft's steady walking speed (4.317 blocks/s)


@dataclass(frozen=True)
class NavigationSettings:
    motion: str = "continuous"          # continuous | teleport
    waypoint_tolerance: float = 1.0     # blocks, at the leg's final target
    pass_tolerance: float = 1.6         # blocks, at intermediate waypoints
    leg_ticks: int = 1200               # game ticks a leg may take at least (60 s)
    stall_ticks: int = 20               # window in which too little progress means stalled
    stall_distance: float = 0.35        # blocks of progress expected in that window
    max_recoveries: int = 6             # per leg, then the leg is abandoned
    teleport_hop: float = 2.0           # blocks per tp in teleport mode
    ground_y: float = 4.0               # feet height for tp
    exit_margin: float = 0.5            # blocks kept between the agent and an exit's tolerance
    grid_name: str = "block_obs"        # the mission's ObservationFromGrid, read to find detours
    gains: ControlGains = ControlGains()


@dataclass(frozen=True)
class LegResult:
    outcome: str      # reached | stopped | timeout | stuck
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


class Navigator:
    def __init__(self, world: World, exits: Sequence[tuple[float, float, float]],
                 settings: NavigationSettings = NavigationSettings()):
        self.world, self.settings = world, settings
        self.exits = tuple(exits)
        self.plain = world.paths
        self.safe = PathFinder(_exit_zone_maze(world.maze, self.exits, settings.exit_margin))

    # -- planning ------------------------------------------------------------------------
    def safe_point(self, x: float, z: float) -> Point:
        """(x, z) itself if it lies in a free cell away from the exits, else the nearest such cell's centre."""
        return self.safe.maze.snap(x, z)

    def waypoints(self, start: Point, target: Point, avoid_exits: bool = True) -> list[Point]:
        """Cell centres from the agent's cell to the target's, ending at the target itself when it
        lies in a free cell. The first centre is dropped when the agent already stands in that cell:
        the straight line from anywhere in a cell to the next cell's centre stays inside the two."""
        finder = self.safe if avoid_exits else self.plain
        maze = finder.maze
        pts = finder.path(start, target)
        if len(pts) > 1 and maze.cell_of(*start) == maze.cell_of(*pts[0]):
            pts = pts[1:]
        if maze.cell_of(*target) == maze.cell_of(*pts[-1]) and maze.is_free(maze.cell_of(*target)):
            pts[-1] = target
        return pts

    def route_distance(self, a: Point, b: Point) -> float:
        return self.safe.distance(a, b)

    def nearest_exit(self, x: float, z: float) -> tuple[float, float, float]:
        return min(self.exits, key=lambda e: math.hypot(e[0] - x, e[1] - z))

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
            budget = max(self.settings.leg_ticks, math.ceil(3 * walk_ticks))
        if self.settings.motion == "teleport":
            return self._hop_to(body, target, stop_when, budget, avoid_exits)
        return self._drive_to(body, target, stop_when, budget, avoid_exits)

    def _hop_to(self, body: Body, target: Point, stop_when, budget: int, avoid_exits: bool) -> LegResult:
        start_ticks = body.ticks
        points = [body.position, *self.waypoints(body.position, target, avoid_exits)]
        y = self.settings.ground_y
        for a, b in zip(points, points[1:]):
            n = max(1, math.ceil(math.dist(a, b) / self.settings.teleport_hop))
            for k in range(1, n + 1):
                if stop_when is not None and stop_when():
                    return LegResult("stopped", body.ticks - start_ticks)
                if body.ticks - start_ticks >= budget:
                    return LegResult("timeout", body.ticks - start_ticks)
                x = a[0] + (b[0] - a[0]) * k / n
                z = a[1] + (b[1] - a[1]) * k / n
                before = body.ticks
                body.act([f"tp {x:.3f} {y:g} {z:.3f}"])
                wait_ticks(body, 1, since=before)   # a free-running world may not have ticked yet
        wait_ticks(body, 1)  # observe where the last hop landed: a tick after it
        return LegResult("reached", body.ticks - start_ticks)

    def _drive_to(self, body: Body, target: Point, stop_when, budget: int, avoid_exits: bool) -> LegResult:
        s = self.settings
        start_ticks = body.ticks
        path = self.waypoints(body.position, target, avoid_exits)
        i = 0
        recoveries = 0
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
            final = i == len(path) - 1
            tx, tz = path[i]
            if math.hypot(tx - x, tz - z) < (s.waypoint_tolerance if final else s.pass_tolerance):
                if final:
                    body.act(STOP.as_malmo())
                    return LegResult("reached", body.ticks - start_ticks, recoveries)
                i += 1
                continue
            if self._stalled(history, body.ticks):
                recoveries += 1
                if recoveries > s.max_recoveries:
                    body.act(STOP.as_malmo())
                    return LegResult("stuck", body.ticks - start_ticks, recoveries)
                self._recover(body, recoveries, path[min(i + 1, len(path) - 1)])
                history.clear()
                path, i = self.waypoints(body.position, target, avoid_exits), 0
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

    def _recover(self, body: Body, attempt: int, goal: Point) -> None:
        """A detour around what the agent sees in its way, if there is one. Else, on odd
        attempts, jump forward (climbs a one-block obstacle); on even ones back off and side-step,
        further each time and to alternate sides, and look for a detour again from there."""
        log.debug("stalled at %s (attempt %d)", body.position, attempt)
        if self._detour(body, goal):
            return
        if attempt % 2 == 1:
            self._hold(body, ["move 1", "turn 0", "jump 1"], 12)
            body.act(["jump 0"])
            return
        side = 1 if (attempt // 2) % 2 else -1
        self._hold(body, ["move -1", "turn 0", "strafe 0"], 8)
        self._hold(body, ["move 0", f"strafe {side}"], 10 * (attempt // 2))
        body.act(["strafe 0"])
        self._detour(body, goal)

    def _detour(self, body: Body, goal: Point) -> bool:
        grid = body.obs.grids.get(self.settings.grid_name)
        route = detour(grid, *body.position, goal) if grid else None
        if route:
            self._follow(body, route)
        return bool(route)

    def _follow(self, body: Body, route: list[Point]) -> None:
        """Walk a short block-level route (a detour), each point within half a block."""
        s = self.settings
        for k, (tx, tz) in enumerate(route):
            final = k == len(route) - 1
            window = TickWindow(body, 2 * s.stall_ticks)
            while window.open():
                x, z = body.position
                if math.hypot(tx - x, tz - z) < 0.5:
                    break
                body.act(steer(x, z, body.yaw, tx, tz, final, s.gains, body.tick_gap).as_malmo())
        body.act(STOP.as_malmo())

    @staticmethod
    def _hold(body: Body, commands: list[str], ticks: int) -> None:
        start = body.ticks
        body.act(commands)
        wait_ticks(body, ticks, since=start)

