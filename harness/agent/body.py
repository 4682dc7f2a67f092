"""The agent's body in one mission: every command goes out and every observation comes back here.

The body is the one place that talks to the MalmoEnv client during a plan run. It keeps the
newest observation, hands each fresh one to the sightings log, and accounts for game ticks
(``TotalTime``), distance walked (``DistanceTravelled``, and the path length from observed
positions, which also counts teleports) and steps.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from harness.malmo.client import MalmoEnvClient
from harness.malmo.observation import Observation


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

    @property
    def ticks(self) -> int:
        """Game ticks from TotalTime; a mission without it counts one tick per step."""
        if self.first_ticks is None or self.last_ticks is None:
            return self.steps
        return self.last_ticks - self.first_ticks

    @property
    def distance_cm(self) -> int:
        """Centimetres walked in this mission according to Minecraft's own statistic."""
        if self.first_distance is None or self.last_distance is None:
            return 0
        return self.last_distance - self.first_distance


class Body:
    def __init__(self, client: MalmoEnvClient, first: Observation,
                 on_observation: Callable[[Observation], None] | None = None, keep_trace: bool = False):
        self.client = client
        self.obs = first
        self.stats = BodyStats()
        self.on_observation = on_observation
        self.done = False
        #: (ticks, x, z, yaw, commands) per step, when asked for (``clt walk`` prints it)
        self.trace: list[tuple[int, float | None, float | None, float | None, tuple[str, ...]]] | None = \
            [] if keep_trace else None
        self._t0 = time.perf_counter()
        self._account(first)
        if on_observation is not None:
            on_observation(first)

    @property
    def position(self) -> tuple[float, float]:
        assert self.obs.x is not None and self.obs.z is not None
        return (self.obs.x, self.obs.z)

    @property
    def yaw(self) -> float:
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

    def act(self, commands: Sequence[str]) -> Observation:
        """Send one step's commands; return the newest observation. Raises MissionOver when done."""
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
            if before.has_position and obs.has_position:
                self.stats.path_blocks += math.hypot(obs.x - before.x, obs.z - before.z)  # type: ignore[operator]
            self.obs = obs
            self._account(obs)
            if self.on_observation is not None:
                self.on_observation(obs)
        if result.done:
            self.done = True
            raise MissionOver("the mission has ended")
        return self.obs

    def wait_for_position(self, max_steps: int = 200) -> None:
        """Step with no command until FullStats has reported a position (real Malmo sends it late)."""
        for _ in range(max_steps):
            if self.obs.has_position:
                return
            self.act([])
        raise MissionOver("no position in the observations (is ObservationFromFullStats enabled?)")
