"""Position-feedback control: from the observed position and yaw to continuous ``turn``/``move``.

Every step the controller reads ``XPos``/``ZPos``/``Yaw`` and commands

- ``turn`` proportional to the heading error, scaled so that the gain is the fraction of the
  error removed per game tick (``turnSpeedDegs / 20`` degrees per tick at ``turn 1``), divided by
  the ticks the command will be held (the ticks between observations: a real client's world
  runs on while the agent thinks). A gain well below 1 keeps the loop stable when observations
  arrive a few ticks late, as they do from a real Minecraft client;
- ``move`` proportional to the distance near the final target and to the cosine of the heading
  error, and zero while the error is large (turn in place first).

Unlike the authors' open-loop ``turn``/``sleep``/``move`` sequences, nothing here depends on wall
clock timing. The module is pure: no sockets, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple


def heading_to(x: float, z: float, tx: float, tz: float) -> float:
    """Minecraft yaw (degrees) that faces from (x, z) towards (tx, tz): 0 = +z, 90 = -x."""
    return math.degrees(math.atan2(-(tx - x), tz - z))


def wrap180(angle: float) -> float:
    """An angle in degrees mapped to (-180, 180]."""
    a = math.fmod(angle + 180.0, 360.0)
    if a <= 0:
        a += 360.0
    return a - 180.0


@dataclass(frozen=True)
class ControlGains:
    turn_speed_degs: float = 480.0   # the mission's ContinuousMovementCommands turnSpeedDegs
    turn_gain: float = 0.35          # fraction of the heading error removed per tick
    turn_in_place_deg: float = 50.0  # no forward motion while the heading error is larger
    slow_radius: float = 2.0         # blocks: full speed further than this from the final target
    min_move: float = 0.25           # do not crawl slower than this near the target


class Command(NamedTuple):
    """One tick's ``turn`` and ``move`` (a tuple: one is made every tick)."""
    turn: float
    move: float

    def as_malmo(self) -> list[str]:
        return [f"turn {self.turn:.3f}", f"move {self.move:.3f}"]


STOP = Command(0.0, 0.0)


def steer(x: float, z: float, yaw: float, tx: float, tz: float, final: bool,
          gains: ControlGains = ControlGains(), held_ticks: int = 1) -> Command:
    """The command that drives from pose (x, z, yaw) towards target (tx, tz), to be held for
    ``held_ticks`` game ticks until the next observation."""
    error = wrap180(heading_to(x, z, tx, tz) - yaw)
    per_tick = gains.turn_speed_degs / 20.0 * max(1, held_ticks)
    turn = max(-1.0, min(1.0, gains.turn_gain * error / per_tick))
    if abs(error) >= gains.turn_in_place_deg:
        return Command(turn, 0.0)
    dist = math.hypot(tx - x, tz - z)
    speed = 1.0 if not final else max(gains.min_move, min(1.0, dist / gains.slow_radius))
    return Command(turn, speed * math.cos(math.radians(error)))
