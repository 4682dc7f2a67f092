"""The free clock (``--clock free``): a mission whose world runs on the wall clock, as a real client's does.

A real Minecraft client ticks every MsPerTick milliseconds whatever its agent does. Here the ticks
that are due by the wall clock are run whenever the connection next hears from its client (so no
thread races the session for the world), with the world standing exactly where a continuously
running one would be by then:

- tick *k* falls at ``start + sum of the first k tick lengths``; each length is MsPerTick times
  ``1 + u`` with ``u`` uniform in ``[-jitter, +jitter]`` (seeded by the mission token);
- the first tick (TotalTime 0's observation) falls ``start_delay`` seconds after the MissionInit:
  world generation on a real client takes seconds, and until then there is no frame;
- a Step returns the latest tick's observation JSON that no Step has returned yet; when there is
  none it waits for the next tick (up to Malmo's 3 s), as a real MalmoEnv Step blocks until there
  is a frame it has not returned, so a client that steps faster than the game ticks gets every
  tick once (``step_waits`` False answers at once instead, ``""`` when no tick passed: the client
  sees the same observation again). Its commands act after that observation was produced, from
  the next tick on, as Malmo runs queued commands after a tick's ``sendData``;
- continuous ``turn``/``pitch`` integrate wall-clock time, ``Δyaw = v · turnSpeedDegs ·
  (50 / MsPerTick) · Δt``, so a tick that lasts longer than MsPerTick turns further.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mock_minecraft.simulation import Mission

#: Malmo's ``COND_WAIT_SECONDS``: how long a Peek or Step waits for a first frame.
FRAME_WAIT_SECONDS = 3.0


@dataclass(frozen=True)
class FreeClockOptions:
    """``--clock free`` and its options (``RunOptions.free_clock``; None there is the stepped clock)."""
    #: Seconds from a MissionInit to the mission's first tick.
    start_delay: float = 0.0
    #: Largest relative deviation of a tick's length from MsPerTick (0 = every tick exactly MsPerTick).
    tick_jitter: float = 0.0
    #: A Step with no new tick waits for the next one (up to 3 s), as Malmo's does; False: it
    #: answers at once with no observation.
    step_waits: bool = True


class FreeClock:
    """One mission's wall-clock ticker."""

    def __init__(self, mission: Mission, options: FreeClockOptions, seed: str = "",
                 now: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep):
        self.mission = mission
        self.jitter = options.tick_jitter
        self.step_waits = options.step_waits
        self._now, self._sleep = now, sleep
        self._rng = random.Random(seed)
        self.nominal = mission.spec.ms_per_tick / 1000.0
        self.first_tick_at = now() + options.start_delay
        #: the wall seconds from the last tick to the next
        self._interval = self._tick_length()
        self._next_tick_at = self.first_tick_at + self._interval
        #: ticks run that no Step has returned the observation of yet
        self._unseen = True

    def _tick_length(self) -> float:
        if not self.jitter:
            return self.nominal
        return self.nominal * (1.0 + self._rng.uniform(-self.jitter, self.jitter))

    @property
    def running(self) -> bool:
        """True once the first tick is in (the world has produced a frame)."""
        return self._now() >= self.first_tick_at

    def wait_for_first_frame(self) -> bool:
        """Block up to Malmo's 3 s for the mission's first tick; True if it has come."""
        delay = self.first_tick_at - self._now()
        if delay > 0:
            self._sleep(min(delay, FRAME_WAIT_SECONDS))
        return self.running

    def catch_up(self) -> int:
        """Run every tick that is due by now (stopping when the mission ends); returns how many."""
        mission, now, ran = self.mission, self._now(), 0
        while self._next_tick_at <= now and mission.ended is None:
            # the turn over this tick: the wall time since the last one, at MsPerTick's rate
            mission.player.turn_factor = self._interval / self.nominal
            mission.advance_tick()
            self._interval = self._tick_length()
            self._next_tick_at += self._interval
            ran += 1
        if ran:
            self._unseen = True
        return ran

    def wait_for_unseen(self) -> None:
        """Block until a tick no Step has returned is in (up to Malmo's 3 s), as a MalmoEnv Step
        waits for a frame it has not returned."""
        if not self.step_waits:
            return
        deadline = self._now() + FRAME_WAIT_SECONDS
        while not self._unseen and self.mission.ended is None:
            now = self._now()
            if now >= deadline:
                return
            self._sleep(max(0.0, min(self._next_tick_at, deadline) - now))
            self.catch_up()

    def step(self, actions: str) -> str:
        """The latest observation not yet returned ("" if none), then this Step's commands
        (call :meth:`catch_up` first)."""
        info = self.take_unseen()
        if self.mission.ended is None:
            self.mission.execute(actions)
        return info

    def take_unseen(self) -> str:
        """The last observation when no Step has returned it yet (the Step after the mission ended)."""
        info = self.mission.observation() if self._unseen else ""
        self._unseen = False
        return info
