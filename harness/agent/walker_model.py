"""A forward model of the walking body: where Malmo's continuous ``move``/``turn`` take it, tick by tick.

Teleport motion walks each leg in this model, with the walker's own controller, and moves the
body along in ``tp`` hops (:mod:`harness.agent.motion`), so the two motions take the same path and
see the same things. The model is Minecraft 1.11.2's walking (``../shared/minecraft/PHYSICS.md``
sections 0 to 4) under Malmo's ContinuousMovementCommands (``../shared/malmo/REFERENCE.md``
section 5): a ``move`` command is reached over 6 ticks, the input is damped by 0.98 and turned by
the yaw into an acceleration of 0.1 x 0.16277136 / f^3 with f = 0.91 x the slipperiness of the
block underfoot (0.02 in the air), the motion decays by f a tick (0.91 in the air) and falls by
gravity; ``turn`` turns ``turnSpeedDegs / 20`` degrees a tick. Values are rounded to 32-bit floats
where Minecraft keeps floats (yaw, the ramped input, command values as ``Float.valueOf`` reads
them), and the body is a 0.6 x 1.8 x 0.6 box whose bottom centre is the position, moved as vanilla's
``Entity.move`` moves it: y, then x, then z against every collision box in the way, then a step of
up to 0.6 where a horizontal move was stopped on the ground. So it steps onto a slab or a carpet,
falls off one, slides along a wall, and slows on what it walks in the air, to the last bit as the
game does, against the blocks it knows.

What it knows is a :class:`WalkerWorld`: the collision boxes of the blocks the walker's block map
has seen under its feet, at its feet and at head height (a column not seen yet: floor if the map
holds it open, a wall if blocked; air above head height). Blocks are taken in their default
shape: a fence's or a pane's arms towards its neighbours are left out. Pure.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Protocol

_F32 = struct.Struct("<f")


def f32(value: float) -> float:
    """The nearest 32-bit float (Java's ``(float)``)."""
    return _F32.unpack(_F32.pack(value))[0]


HALF_WIDTH = 0.3                       # the player's box is 0.6 wide
HEIGHT = 1.8                           # and 1.8 tall
STEP_HEIGHT = 0.6                      # what a walking body steps up onto
INERTIA_TICKS = 6                      # Malmo's mInertiaTicks
INPUT_DAMPING = 0.98                   # EntityLivingBase: moveForward *= 0.98
WALK_SPEED = f32(0.1)                  # the movement-speed attribute
AIR_ACCELERATION = 0.02                # jumpMovementFactor
AIR_FRICTION = 0.91
GRAVITY = 0.08
VERTICAL_DRAG = f32(0.98)
STANDING_MOTION_Y = (0.0 - GRAVITY) * VERTICAL_DRAG    # a body standing on the ground, tick after tick
DEGREES_TO_RADIANS = 0.017453292       # the float Minecraft multiplies by
STILL = 0.003                          # motion below this is zeroed at the start of a tick
FALL_COUNTED = 2.0                     # a landing after this much falling adds to DistanceTravelled

#: A collision box in world coordinates: (minX, minY, minZ, maxX, maxY, maxZ).
Box = tuple[float, float, float, float, float, float]


class WalkerWorld(Protocol):
    """The blocks the walker knows, as its model asks about them (columns by their floors,
    bounds inclusive)."""

    def boxes(self, x0: int, x1: int, z0: int, z1: int) -> list[Box]:
        """Every collision box in those columns."""

    def floor(self, x0: int, x1: int, z0: int, z1: int) -> float | None:
        """The height of a bare floor under all those columns (a whole-column top face, nothing
        above it), or None: where the body stands on it, a move is not clipped (it would not be)."""

    def slipperiness(self, x: int, y: int, z: int) -> float:
        """How slippery the block at (x, y, z) is."""


@lru_cache(maxsize=64)
def ground_physics(slipperiness: float) -> tuple[float, float]:
    """(friction, acceleration) of walking on a block this slippery (``f = slipperiness x 0.91``
    as a float; ``0.1 x 0.16277136 / f^3``)."""
    friction = f32(slipperiness * 0.91)
    return friction, WALK_SPEED * (0.16277136 / (friction * friction * friction))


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
    printed = round(value, 3)
    found = _READ_BACK.get(printed)
    if found is None:
        if len(_READ_BACK) >= 4096:
            _READ_BACK.clear()
        found = _READ_BACK[printed] = max(-1.0, min(1.0, f32(printed)))
    return found


#: command_value's answers, by the 3-decimal value (a plain dict: it is asked twice a tick)
_READ_BACK: dict[float, float] = {}


def _clip(boxes: list[Box], box: list[float], axis: int, d: float) -> float:
    """The part of a move along one axis (0 x, 1 y, 2 z) the box makes before a box's face
    (vanilla's ``calculate{X,Y,Z}Offset``: only boxes overlapping it across the move, strictly)."""
    if d == 0.0:
        return d
    a, b = (1, 2) if axis == 0 else ((0, 2) if axis == 1 else (0, 1))
    lo, hi = box[axis], box[axis + 3]
    a0, a1, b0, b1 = box[a], box[a + 3], box[b], box[b + 3]
    for o in boxes:
        if o[a + 3] > a0 and o[a] < a1 and o[b + 3] > b0 and o[b] < b1:
            if d > 0.0:
                if hi <= o[axis] and o[axis] - hi < d:
                    d = o[axis] - hi
            elif lo >= o[axis + 3] and o[axis + 3] - lo > d:
                d = o[axis + 3] - lo
    return d


def _shifted(box: list[float], axis: int, d: float) -> list[float]:
    out = box[:]
    out[axis] += d
    out[axis + 3] += d
    return out


def _clip_in_order(boxes: list[Box], box: list[float], moves: tuple[float, float, float]):
    """y, then x, then z, each from where the one before left the box: (dx, dy, dz, box)."""
    done = [0.0, 0.0, 0.0]
    for axis in (1, 0, 2):
        done[axis] = _clip(boxes, box, axis, moves[axis])
        box = _shifted(box, axis, done[axis])
    return done[0], done[1], done[2], box


def _step_up(boxes: list[Box], start: list[float], dx: float, dz: float):
    """Vanilla's step: rise (limited over the swept footprint, or over the box's own), move x then z,
    drop back; the variant that gets further wins, the second on a tie. (dx, dz, net dy, drop, box)."""
    best = None
    swept = [start[0] + min(dx, 0.0), start[1], start[2] + min(dz, 0.0),
             start[3] + max(dx, 0.0), start[4], start[5] + max(dz, 0.0)]
    for ceiling in (swept, start):
        rise = _clip(boxes, ceiling, 1, STEP_HEIGHT)
        box = _shifted(start, 1, rise)
        sx = _clip(boxes, box, 0, dx)
        box = _shifted(box, 0, sx)
        sz = _clip(boxes, box, 2, dz)
        variant = (sx, sz, rise, _shifted(box, 2, sz))
        if best is None or variant[0] * variant[0] + variant[1] * variant[1] >= best[0] * best[0] + best[1] * best[1]:
            best = variant
    sx, sz, rise, box = best
    drop = _clip(boxes, box, 1, -rise)
    return sx, sz, rise + drop, drop, _shifted(box, 1, drop)


@dataclass
class WalkerModel:
    """The walking body's state: its box, yaw, motion, whether it stands on the ground, and
    Malmo's movement input."""
    box: list[float]                   # [minX, minY, minZ, maxX, maxY, maxZ]
    yaw: float
    turn_speed_degs: float = 480.0
    motion: list[float] = field(default_factory=lambda: [0.0, STANDING_MOTION_Y, 0.0])
    on_ground: bool = True
    target: float = 0.0                # the commanded forward velocity
    velocity: float = 0.0              # the ramped one
    since_change: int = 0
    turn: float = 0.0
    walked_cm: int = 0                 # as FullStats' DistanceTravelled counts walking
    fallen_cm: int = 0                 # and falls
    fall_distance: float = 0.0
    ticks: int = 0
    _printed: tuple[float, float] = (math.nan, math.nan)    # (yaw, as reported) of the last asked
    #: the position (the box's bottom centre), kept with the box: asked for several times a tick
    x: float = field(init=False)
    z: float = field(init=False)

    def __post_init__(self) -> None:
        self._place()

    def _place(self) -> None:
        box = self.box
        self.x, self.z = (box[0] + box[3]) / 2.0, (box[2] + box[5]) / 2.0

    @classmethod
    def at(cls, x: float, y: float, z: float, yaw: float, turn_speed_degs: float = 480.0) -> WalkerModel:
        """A body standing still on the ground at (x, y, z), facing ``yaw``."""
        return cls([x - HALF_WIDTH, y, z - HALF_WIDTH, x + HALF_WIDTH, y + HEIGHT, z + HALF_WIDTH], f32(yaw),
                   turn_speed_degs)

    @property
    def y(self) -> float:
        return self.box[1]

    @property
    def distance_cm(self) -> int:
        """DistanceTravelled's count: walked on the ground, and fallen."""
        return self.walked_cm + self.fallen_cm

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

    def tick(self, world: WalkerWorld) -> None:
        """One client tick: the input ramps and turns the body, it accelerates, moves, slows, falls."""
        self.since_change += 1
        k = self.since_change
        self.velocity = f32(self.velocity + (self.target - self.velocity) * (k / INERTIA_TICKS)) \
            if k <= INERTIA_TICKS else self.target
        if self.turn:
            self.yaw = f32(self.yaw + self.turn * self.turn_speed_degs / 20.0)
        m = self.motion
        for axis in (0, 1, 2):
            if -STILL < m[axis] < STILL:
                m[axis] = 0.0
        box = self.box
        x, z = self.x, self.z
        if self.on_ground:
            friction, acceleration = ground_physics(
                world.slipperiness(math.floor(x), math.floor(box[1] - 1.0), math.floor(z)))
        else:
            friction, acceleration = AIR_FRICTION, AIR_ACCELERATION
        forward = self.velocity * INPUT_DAMPING
        if forward * forward >= 1e-4:
            push = forward * acceleration / max(abs(forward), 1.0)
            rad = self.yaw * DEGREES_TO_RADIANS
            m[0] += -push * math.sin(rad)
            m[2] += push * math.cos(rad)
        self._move(world)
        m[1] = (m[1] - GRAVITY) * VERTICAL_DRAG
        m[0] *= friction
        m[2] *= friction
        if self.on_ground:
            dx, dz = self.x - x, self.z - z
            self.walked_cm += int(math.sqrt(dx * dx + dz * dz) * 100.0 + 0.5)
        self.ticks += 1

    def _move(self, world: WalkerWorld) -> None:
        """Vanilla's ``Entity.move`` by this tick's motion; an axis stopped loses its motion."""
        box, m = self.box, self.motion
        dx, dy, dz = m
        columns = (math.floor(min(box[0], box[0] + dx)), math.floor(max(box[3], box[3] + dx)),
                   math.floor(min(box[2], box[2] + dz)), math.floor(max(box[5], box[5] + dz)))
        if self.on_ground and dy < 0.0 and world.floor(*columns) == box[1]:
            # on a bare floor: it holds the body up, and nothing is in the way across
            box[0] += dx
            box[3] += dx
            box[2] += dz
            box[5] += dz
            m[1] = 0.0
            self._place()
            self._land(0.0)
            return
        boxes = world.boxes(*columns)
        mx, my, mz, moved = _clip_in_order(boxes, box, (dx, dy, dz))
        fall_dy = my
        if (self.on_ground or (my != dy and dy < 0.0)) and (mx != dx or mz != dz):
            sx, sz, sy, drop, stepped = _step_up(boxes, box, dx, dz)
            if mx * mx + mz * mz < sx * sx + sz * sz:
                mx, my, mz, moved, fall_dy = sx, sy, sz, stepped, drop
        box[:] = moved
        self._place()
        if mx != dx:
            m[0] = 0.0
        if mz != dz:
            m[2] = 0.0
        hit_y = dy != fall_dy
        if hit_y:
            m[1] = 0.0
        self.on_ground = hit_y and dy < 0.0
        self._land(fall_dy)

    def _land(self, dy: float) -> None:
        """``updateFallState``: a landing after two blocks or more counts its fall as distance."""
        if self.on_ground:
            if self.fall_distance >= FALL_COUNTED:
                self.fallen_cm += int(self.fall_distance * 100.0 + 0.5)
            self.fall_distance = 0.0
        elif dy < 0.0:
            self.fall_distance -= dy
