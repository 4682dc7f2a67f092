"""The agent's body in one mission: every command goes out and every observation comes back here.

The body is the one place that talks to the MalmoEnv client during a plan run. It keeps the
newest observation, hands each fresh one to the sightings log, and accounts for game ticks
(``TotalTime``), distance walked (``DistanceTravelled``, and the path length from observed
positions, which also counts teleports) and steps.

Time is the game's, read from the observations: a real client's world runs on its own clock, so a
Step may come back before any tick passed (the same observation again) or several ticks on. Waits
are therefore counted in ticks (:class:`TickWindow`, :func:`wait_ticks`), bounded in wall seconds
should the game's clock stop, and a Step that brought nothing new is followed by a short pause, so
that waiting for a tick costs a few Steps, not thousands.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from harness.malmo.client import MalmoEnvClient
from harness.malmo.observation import Observation


#: Minecraft's steady walking speed (4.317 blocks/s), at which teleport hops are charged.
WALK_BLOCKS_PER_TICK = 0.2159
#: Pause after a Step that brought no new observation: the first, doubled on each repeat up to the last.
REPEAT_PAUSE_S = (0.001, 0.016)
#: Wall seconds a wait for a few game ticks may last: a real client ticks every 50 ms (less with a
#: lowered MsPerTick), so a wait this long means the game's clock has stopped.
TICK_WAIT_WALL_S = 10.0
#: Game ticks a teleport waits for an observation that shows where it landed.
LANDING_TICKS = 5


class MissionOver(Exception):
    """The mission ended (time up, an exit marker reached, or the server quit it)."""


@dataclass
class BodyStats:
    steps: int = 0
    first_ticks: int | None = None
    last_ticks: int | None = None
    first_distance: int | None = None
    last_distance: int | None = None
    path_blocks: float = 0.0
    wall_s: float = 0.0
    #: Teleporting, the mission's clock and distance are its walker's: the ticks it walked beyond
    #: those the server ran, and the centimetres DistanceTravelled leaves out.
    hop_ticks: float = 0.0
    hop_cm: float = 0.0

    @property
    def server_ticks(self) -> int:
        """Game ticks from TotalTime; a mission without it counts one tick per step."""
        if self.first_ticks is None or self.last_ticks is None:
            return self.steps
        return self.last_ticks - self.first_ticks

    @property
    def ticks(self) -> int:
        """Game ticks of the mission as walking reads them (the server's plus those charged to hops)."""
        return self.server_ticks + math.floor(self.hop_ticks + 1e-9)

    @property
    def distance_cm(self) -> int:
        """Centimetres walked in this mission: Minecraft's own statistic plus the hops charged."""
        walked = 0 if self.first_distance is None or self.last_distance is None \
            else self.last_distance - self.first_distance
        return walked + round(self.hop_cm)


class Body:
    def __init__(self, client: MalmoEnvClient, first: Observation,
                 on_observation: Callable[[Observation], None] | None = None, keep_trace: bool = False,
                 time_limit_ticks: int | None = None):
        self.client = client
        self.obs = first
        self.stats = BodyStats()
        self.on_observation = on_observation
        self.watchers: list[Callable[[Observation], None]] = []
        #: The mission's ServerQuitFromTimeUp in ticks: teleport hops charged past it end the mission.
        self.time_limit_ticks = time_limit_ticks
        #: The mission's observation grids and ranges, read from the XML the client started it with:
        #: the extents the agent works with (harness.malmo.mission_ranges).
        self.ranges = client.ranges
        #: The navigator's block-level knowledge of this mission (harness.agent.local_map.BlockMap).
        self.block_map = None
        #: Teleporting: the walker this body stands in for (harness.agent.motion.Teleporting)
        self.walker = None
        self.done = False
        #: (ticks, x, z, yaw, commands) per step, when asked for (``clt walk`` prints it)
        self.trace: list[tuple[int, float | None, float | None, float | None, tuple[str, ...]]] | None = \
            [] if keep_trace else None
        self._t0 = time.perf_counter()
        self._repeats = 0           # Steps in a row that brought no new observation
        #: game ticks between the last two observations (1 on a stepped mock; more when the agent
        #: is slower than a free-running world), for the controller's gain
        self.tick_gap = 1
        self._account(first)
        if on_observation is not None:
            on_observation(first)

    @property
    def position(self) -> tuple[float, float]:
        """Where the body is; teleporting, where its walker is (the body stands in for it)."""
        if self.walker is not None:
            return self.walker.position
        assert self.obs.x is not None and self.obs.z is not None
        return (self.obs.x, self.obs.z)

    @property
    def yaw(self) -> float:
        if self.walker is not None:
            return self.walker.yaw
        assert self.obs.yaw is not None
        return self.obs.yaw

    @property
    def ticks(self) -> int:
        """Game ticks since the mission's first observation."""
        return self.stats.ticks

    def _account(self, obs: Observation) -> None:
        s = self.stats
        if obs.total_time is not None:
            s.first_ticks = obs.total_time if s.first_ticks is None else s.first_ticks
            s.last_ticks = obs.total_time
        if obs.distance_travelled is not None:
            s.first_distance = obs.distance_travelled if s.first_distance is None else s.first_distance
            s.last_distance = obs.distance_travelled

    def act(self, commands: Sequence[str], dispatch: bool = True) -> Observation:
        """Send one step's commands; return the newest observation. Raises MissionOver when done.
        ``dispatch`` False keeps a fresh observation from the sightings and the block map, and its
        move out of the path walked (a teleporting body's look-around: what it shows them is its
        walker's views, and the path is its walker's, which the walker counts)."""
        if self.done:
            raise MissionOver("the mission has ended")
        before = self.obs
        if self.trace is not None:
            self.trace.append((self.ticks, before.x, before.z, before.yaw, tuple(commands)))
        result = self.client.step(commands)
        self.stats.steps += 1
        self.stats.wall_s = time.perf_counter() - self._t0
        if result.fresh:
            obs = result.observation
            if obs.total_time is not None and before.total_time is not None:
                self.tick_gap = max(1, obs.total_time - before.total_time)
            if dispatch and before.has_position and obs.has_position:
                self.stats.path_blocks += math.hypot(obs.x - before.x, obs.z - before.z)  # type: ignore[operator]
            self.obs = obs
            self._account(obs)
            if dispatch:
                self.dispatch(obs)
            self._repeats = 0
        elif not result.done:
            first, last = REPEAT_PAUSE_S
            time.sleep(min(last, first * 2 ** self._repeats))
            self._repeats += 1
        if result.done:
            self.done = True
            raise MissionOver("the mission has ended")
        return self.obs

    def dispatch(self, obs: Observation) -> None:
        """Show an observation to the sightings log and the watchers (the block map)."""
        if self.on_observation is not None:
            self.on_observation(obs)
        for watch in self.watchers:
            watch(obs)

    def jump(self, x: float, y: float, z: float, yaw: float, ticks: int, distance_cm: int,
             until: Callable[[Observation], bool] | None = None) -> Observation:
        """``tp`` to where the walker the body stands in for has walked, facing its way, and take
        the mission's clock and distance to be the walker's (``ticks`` since the mission began,
        ``distance_cm`` walked). Returns the observation that shows the body there (not
        dispatched). Past the mission's time limit the mission is over, as walking would find it.
        ``until``: once there, stand (while the game's clock is behind the walker's) until an
        observation meets it: an item the walker would pick up whose pickup delay the game's
        clock, lagging behind, has not yet run out."""
        try:
            self.act([f"tp {x:.3f} {y:g} {z:.3f}", f"setYaw {yaw:.3f}"], dispatch=False)
            window = TickWindow(self, LANDING_TICKS)
            # a real client runs a Step's commands after the observation it returns: wait (a few
            # ticks at most) for one that shows the body where it went (a stepped mock's does)
            while math.dist((self.obs.x, self.obs.z), (x, z)) > 0.01 and window.open():
                self.act([], dispatch=False)
            while until is not None and not until(self.obs) and self.stats.server_ticks < ticks:
                self.act([], dispatch=False)
        finally:        # the jump that reaches an exit marker ends the mission: its time counts too
            s = self.stats
            s.hop_ticks = ticks - s.server_ticks
            walked = 0 if s.first_distance is None or s.last_distance is None else s.last_distance - s.first_distance
            s.hop_cm = distance_cm - walked
        self._check_time_limit()
        return self.obs

    def _check_time_limit(self) -> None:
        if self.time_limit_ticks is not None and self.ticks >= self.time_limit_ticks:
            self.done = True
            raise MissionOver("the mission's time limit is up (teleport hops charged as walking)")

    def wait_for_position(self, max_ticks: int = 200, max_wall_s: float = 3 * TICK_WAIT_WALL_S) -> None:
        """Step with no command until FullStats has reported a position (real Malmo sends it late)."""
        window = TickWindow(self, max_ticks, max_wall_s=max_wall_s)
        while not self.obs.has_position:
            if not window.open():
                raise MissionOver("no position in the observations (is ObservationFromFullStats enabled?)")
            self.act([])


class TickWindow:
    """Open until ``ticks`` game ticks have passed since ``since`` (default: now), or, should the
    game's clock stop, until ``max_wall_s`` wall seconds have."""

    def __init__(self, body: Body, ticks: int, since: int | None = None, max_wall_s: float = TICK_WAIT_WALL_S):
        self.body, self.ticks = body, ticks
        self.since = body.ticks if since is None else since
        self.deadline = time.monotonic() + max_wall_s

    @property
    def elapsed(self) -> int:
        return self.body.ticks - self.since

    def open(self) -> bool:
        return self.elapsed < self.ticks and time.monotonic() < self.deadline


def wait_ticks(body: Body, ticks: int, since: int | None = None, max_wall_s: float = TICK_WAIT_WALL_S) -> None:
    """Step with no command until ``ticks`` game ticks have passed since ``since`` (default: now)."""
    window = TickWindow(body, ticks, since, max_wall_s)
    while window.open():
        body.act([])
