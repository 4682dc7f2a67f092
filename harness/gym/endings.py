"""Why a mission ended, as Gymnasium's ``terminated`` and ``truncated``.

MalmoEnv says that a mission is done, not why. The env reads the reason off what it knows, in
this order:

1. the agent has sent ``quit`` (MissionQuitCommands): terminated, ``quit``;
2. FullStats says the agent is dead (``IsAlive`` false, ``Life`` 0): terminated, ``death``;
3. the agent stands at an AgentQuitFromReachingPosition marker (within its tolerance, plus
   ``POSITION_SLACK`` blocks for FullStats' lag): terminated, ``position``;
4. the mission's time limit (ServerQuitFromTimeUp / AgentQuitFromTimeUp, ceil(ms / 50) game
   ticks) has run out, to within ``margin`` ticks: truncated, ``time limit``;
5. anything else (a block type touched, an item collected, another agent's end): terminated,
   ``agent quit``.

Game ticks are counted from FullStats' ``TotalTime`` (from 0 in a world made for the mission,
``forceReset``; otherwise from the first observation's to the last's);
without FullStats, from the Steps on a stepped mock (ticks per step each), else from the wall
clock at the mission's MsPerTick. The margin covers the ticks between the quit producer's count
and what the observations show (on a stepped mock the reset's Step ran one Step's ticks before
the first observation, plus ``--lag``; on a real client FullStats lags a tick or more), so an
agent-side end within the margin's last ticks reads as truncated.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from harness.gym.handlers import MissionHandlers
from harness.malmo.observation import Observation

POSITION_SLACK = 0.5      # blocks: about two ticks of walking
DEFAULT_MARGIN = 5        # ticks, on a real client or a free-running mock


@dataclass(frozen=True)
class Ending:
    terminated: bool
    truncated: bool
    reason: str


class MissionClock:
    """The game ticks one mission has run, as far as the env can tell."""

    def __init__(self, handlers: MissionHandlers, first: Observation, ticks_per_step: int | None):
        self.ms_per_tick = handlers.ms_per_tick
        self.ticks_per_step = ticks_per_step      # None: the world runs on its own clock
        self.new_world = handlers.new_world
        self.first_total = first.total_time
        self.last_total = first.total_time
        self.steps = 0
        self.started = time.monotonic()

    def step(self, observation: Observation) -> None:
        self.steps += 1
        if observation.total_time is not None:
            if self.first_total is None:
                self.first_total = observation.total_time
            self.last_total = observation.total_time

    @property
    def ticks(self) -> float:
        if self.first_total is not None and self.last_total is not None:
            return float(self.last_total - (0 if self.new_world else self.first_total))
        if self.ticks_per_step is not None:
            return float(self.steps * self.ticks_per_step)
        return (time.monotonic() - self.started) * 1000.0 / self.ms_per_tick


def _dead(observation: Observation) -> bool:
    raw = observation.raw
    life = raw.get("Life")
    return raw.get("IsAlive") is False or (isinstance(life, (int, float)) and life <= 0)


def _at_marker(handlers: MissionHandlers, observation: Observation) -> bool:
    if observation.x is None or observation.y is None or observation.z is None:
        return False
    return any(math.dist((observation.x, observation.y, observation.z), (m.x, m.y, m.z)) <= m.tolerance + POSITION_SLACK
               for m in handlers.quit_markers)


def ending(handlers: MissionHandlers, clock: MissionClock, last: Observation, *, quit_sent: bool,
           margin: int) -> Ending:
    """The reading of a mission that has just ended."""
    if quit_sent:
        return Ending(True, False, "quit")
    if _dead(last):
        return Ending(True, False, "death")
    if _at_marker(handlers, last):
        return Ending(True, False, "position")
    limit = handlers.time_limit_ticks
    if limit is not None and clock.ticks >= limit - margin:
        return Ending(False, True, "time limit")
    return Ending(True, False, "agent quit")
