"""A forward model of the walking body: where Malmo's continuous ``move``/``turn`` take it, tick by tick.

Teleport motion walks each leg in this model, with the walker's own controller, and moves the
body along in ``tp`` hops (:mod:`harness.agent.navigation`), so the two motions take the same
path and see the same things. The model is Minecraft 1.11.2's walking on flat ground
(``../shared/minecraft/PHYSICS.md`` section 1) under Malmo's ContinuousMovementCommands
(``../shared/malmo/REFERENCE.md`` section 5): a ``move`` command is reached over 6 ticks, the input
is damped by 0.98 and turned by the yaw into an acceleration of 0.1 x 0.16277136 / 0.546^3, the
motion decays by 0.546 a tick; ``turn`` turns ``turnSpeedDegs / 20`` degrees a tick. Values are
rounded to 32-bit floats where Minecraft keeps floats (yaw, the ramped input, command values as
``Float.valueOf`` reads them), and the body is a 0.6-wide box whose centre is the position, so on
a stepped world its positions are the walker's to the last bit while nothing is in the way.

What is in the way is what the walker knows: the collision boxes of the blocks its block map
has seen at its feet and head height (a column not seen yet: whole if the map holds it blocked)
stop the box, x then z as vanilla resolves a move, so the model slides along a wall as the walker
does (blocks in their default shape: a fence's or a pane's arms towards its neighbours are left
out; a block at the feet low enough to step onto is walked over, at the same height). Pure.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

_F32 = struct.Struct("<f")


def f32(value: float) -> float:
    """The nearest 32-bit float (Java's ``(float)``)."""
    return _F32.unpack(_F32.pack(value))[0]


HALF_WIDTH = 0.3                       # the player's box is 0.6 wide
INERTIA_TICKS = 6                      # Malmo's mInertiaTicks
INPUT_DAMPING = 0.98                   # EntityLivingBase: moveForward *= 0.98
FRICTION = f32(0.6 * 0.91)             # default slipperiness x 0.91, on the ground
ACCELERATION = f32(0.1) * (0.16277136 / (FRICTION * FRICTION * FRICTION))
DEGREES_TO_RADIANS = 0.017453292       # the float Minecraft multiplies by
STILL = 0.003                          # motion below this is zeroed at the start of a tick

#: The obstacles in the block column (floor x, floor z), as (x0, z0, x1, z1) in world coordinates.
Footprints = Callable[[int, int], "tuple[tuple[float, float, float, float], ...]"]
#: Whether columns x0..x1 by z0..z1 (floors, inclusive) hold no obstacles.
ClearColumns = Callable[[int, int, int, int], bool]


def as_printed(value: float) -> float:
    """A 32-bit float as JSON shows it (``Float.toString``: the fewest digits that read back as
    it), read back as a Python float."""
    for digits in (6, 7, 8, 9):
        text = "%.*g" % (digits, value)
        if f32(float(text)) == value:
            return float(text)
    return value


def command_value(value: float) -> float:
    """A ``turn``/``move`` value as the agent writes it (3 decimals) and Malmo reads it back,
    clamped to [-1, 1]. ``round(value, 3)`` is the float those 3 decimals read back as (both
    round the exact value the same way), and there are few of them: the rest is kept."""
    return _read_back(round(value, 3))


@lru_cache(maxsize=4096)
def _read_back(printed: float) -> float:
    return max(-1.0, min(1.0, f32(printed)))


@dataclass
class WalkerModel:
    """The walking body's state: its box (x0, x1, z0, z1), yaw, motion and Malmo's movement input."""
    x0: float
    x1: float
    z0: float
    z1: float
    yaw: float
    turn_speed_degs: float = 480.0
    mx: float = 0.0
    mz: float = 0.0
    target: float = 0.0                # the commanded forward velocity
    velocity: float = 0.0              # the ramped one
    since_change: int = 0
    turn: float = 0.0
    walked_cm: int = 0                 # as FullStats' DistanceTravelled counts walking
    ticks: int = 0
    _printed: tuple[float, float] = (math.nan, math.nan)    # (yaw, as reported) of the last asked

    @classmethod
    def at(cls, x: float, z: float, yaw: float, turn_speed_degs: float = 480.0) -> WalkerModel:
        """A body standing still at (x, z), facing ``yaw``."""
        return cls(x - HALF_WIDTH, x + HALF_WIDTH, z - HALF_WIDTH, z + HALF_WIDTH, f32(yaw), turn_speed_degs)

    @property
    def x(self) -> float:
        return (self.x0 + self.x1) / 2.0

    @property
    def z(self) -> float:
        return (self.z0 + self.z1) / 2.0

    @property
    def reported_yaw(self) -> float:
        """The yaw FullStats reports (the server's, modulo 360), as the agent reads it back from
        the JSON: the float printed with the fewest digits that read back as it."""
        if self._printed[0] != self.yaw:
            self._printed = (self.yaw, as_printed(f32(math.fmod(self.yaw, 360.0))))
        return self._printed[1]

    def command(self, turn: float | None = None, move: float | None = None) -> None:
        """``turn v`` and ``move v``: they act from the next tick."""
        if turn is not None:
            self.turn = command_value(turn)
        if move is not None:
            value = command_value(move)
            if value != self.target:
                self.target, self.since_change = value, 0

    def tick(self, blocked: Footprints | None = None, clear: ClearColumns | None = None) -> None:
        """One client tick: the input ramps and turns the body, it accelerates, moves, slows.
        ``clear``, if given, says whether columns are free of obstacles, for a whole region at once:
        where every column the move sweeps is, the move is not clipped (it would not be)."""
        self.since_change += 1
        k = self.since_change
        self.velocity = f32(self.velocity + (self.target - self.velocity) * (k / INERTIA_TICKS)) \
            if k <= INERTIA_TICKS else self.target
        if self.turn:
            self.yaw = f32(self.yaw + self.turn * self.turn_speed_degs / 20.0)
        if -STILL < self.mx < STILL:
            self.mx = 0.0
        if -STILL < self.mz < STILL:
            self.mz = 0.0
        forward = self.velocity * INPUT_DAMPING
        if forward * forward >= 1e-4:
            push = forward * ACCELERATION / max(abs(forward), 1.0)
            rad = self.yaw * DEGREES_TO_RADIANS
            self.mx += -push * math.sin(rad)
            self.mz += push * math.cos(rad)
        x, z = self.x, self.z
        if blocked is not None and clear is not None and clear(
                math.floor(min(self.x0, self.x0 + self.mx)), math.floor(max(self.x1, self.x1 + self.mx)),
                math.floor(min(self.z0, self.z0 + self.mz)), math.floor(max(self.z1, self.z1 + self.mz))):
            blocked = None      # the columns both clips would look at (x, then z from the moved box)
        self._move(blocked)
        dx, dz = self.x - x, self.z - z
        self.walked_cm += int(math.sqrt(dx * dx + dz * dz) * 100.0 + 0.5)
        self.mx *= FRICTION
        self.mz *= FRICTION
        self.ticks += 1

    def _move(self, blocked: Footprints | None) -> None:
        """x, then z from where x left the box (vanilla's order); a stopped axis loses its motion."""
        dx = self.mx if blocked is None else self._clip(self.mx, blocked, along_x=True)
        self.x0 += dx
        self.x1 += dx
        dz = self.mz if blocked is None else self._clip(self.mz, blocked, along_x=False)
        self.z0 += dz
        self.z1 += dz
        if dx != self.mx:
            self.mx = 0.0
        if dz != self.mz:
            self.mz = 0.0

    def _clip(self, d: float, footprints: Footprints, along_x: bool) -> float:
        """The part of a move along one axis the box makes before an obstacle's face (vanilla's
        ``calculateXOffset``: only obstacles overlapping the box across the move, strictly)."""
        if d == 0.0:
            return d
        lo, hi = (self.x0, self.x1) if along_x else (self.z0, self.z1)
        o_lo, o_hi = (self.z0, self.z1) if along_x else (self.x0, self.x1)
        near = range(math.floor(lo + d), math.floor(hi) + 1) if d < 0 else range(math.floor(lo), math.ceil(hi + d))
        for o in range(math.floor(o_lo), math.ceil(o_hi)):
            for c in near:
                for fx0, fz0, fx1, fz1 in (footprints(c, o) if along_x else footprints(o, c)):
                    a0, a1, b0, b1 = (fx0, fx1, fz0, fz1) if along_x else (fz0, fz1, fx0, fx1)
                    if b1 <= o_lo or b0 >= o_hi:
                        continue
                    if d > 0 and a0 >= hi:
                        d = min(d, a0 - hi)
                    elif d < 0 and a1 <= lo:
                        d = max(d, a1 - lo)
        return d
