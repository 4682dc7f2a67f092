"""The two motions, one walker: what a leg's controller commands, done on the game or in a model.

The navigator (:mod:`harness.agent.navigation`) plans the route and follows a leg with position
feedback, a command per tick, through a :class:`Motion`: the small interface below. Which one is
the config's ``agent.motion``, looked up in the motion registry (:data:`harness.registry.MOTIONS`),
whose :class:`MotionMode` entries say how to start one; the built-in two:

- :class:`Walking` (``continuous``) sends each command to the game and reads the body's new pose
  from the observation that comes back, which the sightings log and the block map see;
- :class:`Teleporting` (``teleport``) gives each command to a model of the walking body
  (:mod:`harness.agent.walker_model`) and shows the sightings log and the block map the view the
  walker would have had at the model's position (:mod:`harness.agent.views`), cut from the body's
  last look-around; when the model nears the edge of what that covers (or steps down below the
  layers it holds), the body jumps there (``tp``) and looks around again. So it sees what walking
  would see, tick by tick, stops where the walker would stop, and takes its time and distance: a
  teleport run is a walk, fast-forwarded.

Teleporting, the model starts still where the mission put the body and keeps its speed and
turning from leg to leg, as the walking body does. A look-around holds while nothing in it moves;
while something does (drawn items fall for the first ticks of a mission, and items pushed out of
blocks fly for a second or two), the body jumps after the model every tick, in step with the
game, so the walker sees each item where it is at that tick (and the body picks up what the
walker would). Where the walker comes within reach of picking an item up, the body jumps there
too: the game picks it up, and the views that follow no longer show it, as the walker's would not.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol

from harness.agent.body import Body, wait_ticks
from harness.agent.controller import Command
from harness.agent.local_map import BlockMap
from harness.agent.views import LookAround
from harness.agent.walker_model import Box, WalkerModel, f32
from clt_world.blocks import collision_boxes, slipperiness
from harness.registry import MOTIONS

Point = tuple[float, float]
Marker = tuple[float, float, float, float]      # an exit marker: x, y, z, tolerance

#: How far the model may move in a tick, at most: a jump comes before it could leave the view.
TICK_REACH = 0.35
WALL_HEIGHT = 4            # blocks from the floor: how high a column the map holds blocked stands
GROUND = "stone"           # what the walker takes to be under the floor, and the floor where not seen


@lru_cache(maxsize=4096)
def block_boxes(name: str | None, y: int) -> tuple[Box, ...]:
    """A block's collision boxes at height ``y``, within its column (x and z from 0 to 1)."""
    if not name:
        return ()
    return tuple((b[0], b[1] + y, b[2], b[3], b[4] + y, b[5]) for b in collision_boxes(name))


def marker_reached(x: float, y: float, z: float, markers: Sequence[Marker]) -> bool:
    """Malmo's AgentQuitFromReachingPosition test for feet at (x, y, z): the 3-D distance to a
    marker, as a 32-bit float, within its tolerance (a float too). y counts: a walker on a slab
    is that much further away."""
    for ex, ey, ez, tol in markers:
        dx, dy, dz = x - ex, y - ey, z - ez
        if f32(math.sqrt(dx * dx + dy * dy + dz * dz)) <= f32(tol):
            return True
    return False


class KnownBlocks:
    """The walker's world (:class:`~harness.agent.walker_model.WalkerWorld`) as its block map
    knows it: a seen column's blocks under the feet, at the feet and at head height, solid
    ground below them and air above; a column not seen yet is floor if the map holds it open,
    a wall if blocked (off the map too). The answers are kept, per column and per region of
    columns, until the map changes there: the model asks about the same few columns tick after
    tick, while the map changes a row of columns at a time."""

    def __init__(self, bmap: BlockMap):
        self.bmap = bmap
        self.ground = bmap.ground_y            # the floor's top: the body's feet on open ground
        #: column -> (its boxes, its bare floor's height or None, the slipperiness under the feet)
        self._columns: dict[tuple[int, int], tuple[tuple[Box, ...], float | None, float]] = {}
        self._boxes: dict[tuple[int, int, int, int], list[Box]] = {}
        self._floors: dict[tuple[int, int, int, int], float | None] = {}
        #: column -> the regions kept that hold it: a change forgets those only (the map learns
        #: a row of new columns at the edge of the view while the walker asks about its own)
        self._regions: dict[tuple[int, int], list[tuple[int, int, int, int]]] = {}
        self._changes_read = len(bmap.changes)

    def column(self, x: int, z: int) -> tuple[tuple[Box, ...], float | None, float]:
        """Column (x, z)'s collision boxes in world coordinates, the height of its bare floor (a
        box across the whole column with nothing above it; None if there is none), and how
        slippery the block under the feet is."""
        if len(self.bmap.changes) != self._changes_read:
            self._forget_changed()
        return self._column(x, z)

    def _column(self, x: int, z: int) -> tuple[tuple[Box, ...], float | None, float]:
        found = self._columns.get((x, z))
        if found is None:
            found = self._columns[(x, z)] = self._read_column(x, z)
        return found

    def _read_column(self, x: int, z: int) -> tuple[tuple[Box, ...], float | None, float]:
        bmap, g = self.bmap, self.ground
        i = bmap.index(x + 0.5, z + 0.5)
        seen = None if i is None else bmap.seen_blocks(i)
        if seen is None:
            open_ = i is not None and bmap.open[i]
            local = [(0.0, g - 1.0, 0.0, 1.0, float(g if open_ else g + WALL_HEIGHT), 1.0)]
            slip = slipperiness(None)
        else:
            below, feet, head = seen
            local = [*block_boxes(GROUND, g - 2), *block_boxes(below or GROUND, g - 1),
                     *block_boxes(feet, g), *block_boxes(head, g + 1)]
            slip = slipperiness(below)
        top = max(b[4] for b in local)
        whole = any(b[4] == top and b[0] <= 0.0 and b[2] <= 0.0 and b[3] >= 1.0 and b[5] >= 1.0 for b in local)
        boxes = tuple((x + a, b, z + c, x + d, e, z + f) for a, b, c, d, e, f in local)
        return boxes, (top if whole else None), slip

    def boxes(self, x0: int, x1: int, z0: int, z1: int) -> list[Box]:
        if len(self.bmap.changes) != self._changes_read:
            self._forget_changed()
        key = (x0, x1, z0, z1)
        found = self._boxes.get(key)
        if found is None:
            found = self._boxes[key] = [b for x in range(x0, x1 + 1) for z in range(z0, z1 + 1)
                                        for b in self._column(x, z)[0]]
            self._file(key)
        return found

    def floor(self, x0: int, x1: int, z0: int, z1: int) -> float | None:
        if len(self.bmap.changes) != self._changes_read:
            self._forget_changed()
        key = (x0, x1, z0, z1)
        floors = self._floors
        if key in floors:
            return floors[key]
        columns, height = self._columns, None
        self._file(key)
        for x in range(x0, x1 + 1):
            for z in range(z0, z1 + 1):
                found = (columns.get((x, z)) or self._column(x, z))[1]
                if found is None or (height is not None and found != height):
                    floors[key] = None
                    return None
                height = found
        floors[key] = height
        return height

    def _file(self, key: tuple[int, int, int, int]) -> None:
        """Note a region kept under each of its columns."""
        x0, x1, z0, z1 = key
        regions = self._regions
        for x in range(x0, x1 + 1):
            for z in range(z0, z1 + 1):
                regions.setdefault((x, z), []).append(key)

    def slipperiness(self, x: int, y: int, z: int) -> float:
        layer = y - (self.ground - 1)
        if layer == 0:
            if len(self.bmap.changes) != self._changes_read:
                self._forget_changed()
            return (self._columns.get((x, z)) or self._column(x, z))[2]
        i = self.bmap.index(x + 0.5, z + 0.5)
        seen = None if i is None else self.bmap.seen_blocks(i)
        return slipperiness(seen[layer] if seen is not None and 0 < layer <= 2 else None)

    def _forget_changed(self) -> None:
        """Forget what was read of the columns the block map has changed since, and the regions
        that hold them (they are put together again from the columns kept)."""
        changes = self.bmap.changes
        nx, x0, z0 = self.bmap.nx, self.bmap.x0, self.bmap.z0
        columns, regions, boxes, floors = self._columns, self._regions, self._boxes, self._floors
        for i in changes[self._changes_read:]:
            column = (x0 + i % nx, z0 + i // nx)
            columns.pop(column, None)
            for key in regions.pop(column, ()):
                boxes.pop(key, None)
                floors.pop(key, None)
        self._changes_read = len(changes)


class Motion(Protocol):
    """How a body goes where the controller steers it, one command per tick."""

    body: Body

    @property
    def position(self) -> Point: ...          # where the walker is (x, z)

    @property
    def yaw(self) -> float: ...

    @property
    def ticks(self) -> int: ...               # game ticks since the mission began

    @property
    def tick_gap(self) -> int: ...            # ticks between the positions it reports

    def act(self, command: Command) -> None: ...                      # one tick's turn/move

    def hold(self, commands: Sequence[str], ticks: int) -> None: ...  # Malmo commands held for ticks

    def finish(self) -> None: ...             # the leg is over: the body catches up with the walker


@dataclass(frozen=True)
class MotionMode:
    """One entry of the motion registry: ``start(body, block_map, markers, ground_y,
    turn_speed_degs)`` gives the leg's :class:`Motion` (``markers``: the mission's exit markers,
    (x, y, z, tolerance) each); ``looks_around``: the mission's observation ranges are widened
    so that the body's look-around covers what a walker would see on the way
    (:mod:`harness.agent.views`)."""
    name: str
    start: Callable[[Body, BlockMap, Sequence[Marker], float, float], Motion]
    looks_around: bool = False


class Walking:
    """``continuous``: the commands go to the game."""

    def __init__(self, body: Body):
        self.body = body

    @classmethod
    def of(cls, body: Body, bmap: BlockMap, markers: Sequence[Marker], ground_y: float,
           turn_speed_degs: float) -> Walking:
        """A walk on the game (the block map and the rest are the game's business)."""
        return cls(body)

    @property
    def position(self) -> Point:
        return self.body.position

    @property
    def yaw(self) -> float:
        return self.body.yaw

    @property
    def ticks(self) -> int:
        return self.body.ticks

    @property
    def tick_gap(self) -> int:
        return self.body.tick_gap

    def act(self, command: Command) -> None:
        self.body.act(command.as_malmo())

    def hold(self, commands: Sequence[str], ticks: int) -> None:
        start = self.body.ticks
        self.body.act(commands)
        wait_ticks(self.body, ticks, since=start)

    def finish(self) -> None:
        """Nothing to catch up: the body is where the walker is."""


class Teleporting:
    """``teleport``: the commands go to the walker's model; the body jumps after it."""

    def __init__(self, body: Body, bmap: BlockMap, markers: Sequence[Marker], ground_y: float,
                 turn_speed_degs: float):
        self.body, self.bmap, self.markers, self.ground_y = body, bmap, tuple(markers), ground_y
        self.start_ticks, self.start_cm = body.ticks, body.stats.distance_cm
        x, z = body.position
        y = body.obs.y if body.obs.y is not None else ground_y
        self.model = WalkerModel.at(x, y, z, body.yaw, turn_speed_degs)
        self.look = LookAround(body.obs, body.ranges)
        self.at_body = True            # the body stands where the model is
        self._shown: tuple | None = None
        self._exit_check_at = 0
        self.world = KnownBlocks(bmap)

    @classmethod
    def of(cls, body: Body, bmap: BlockMap, markers: Sequence[Marker], ground_y: float,
           turn_speed_degs: float) -> Teleporting:
        """The body's walker: made on the mission's first leg, kept for the next ones."""
        if body.walker is None:
            body.walker = cls(body, bmap, markers, ground_y, turn_speed_degs)
        return body.walker

    @property
    def position(self) -> Point:
        return (self.model.x, self.model.z)

    @property
    def yaw(self) -> float:
        return self.model.reported_yaw

    @property
    def ticks(self) -> int:
        return self.start_ticks + self.model.ticks

    @property
    def tick_gap(self) -> int:
        return 1

    def act(self, command: Command) -> None:
        self.command(command.turn, command.move)

    def command(self, turn: float | None = None, move: float | None = None) -> None:
        """One tick of the walker under this command; what it would see, shown (when it differs
        from what it saw last: the same view again tells the sightings and the map nothing)."""
        m = self.model
        if not self.look.covers(m.x, m.z, TICK_REACH):
            self.finish()
        m.command(turn, move)
        x, z = m.x, m.z
        m.tick(self.world)
        self.body.stats.path_blocks += math.hypot(m.x - x, m.z - z)    # the path walked, as walking counts it
        self.at_body = False
        limit = self.body.time_limit_ticks
        if self.reaches_exit() or (limit is not None and self.ticks >= limit):
            self.finish()            # the mission ends there, as the walker's would (MissionOver)
        elif not self.look.settled:
            self.finish()            # in step with the game while something moves
        elif math.floor(m.y) != self.look.fy:
            self.finish()            # a step down out of the look's layers: the body looks from there
        elif self.look.within_pickup(m.box):
            self.finish(picking_up=True)   # the body picks it up, and the next views are without it
        x, y, z = m.x, m.y, m.z
        # what a view depends on: the grid window (the floored position), the items in range,
        # and where the lookups place it (they change at whole and half blocks)
        shown = (math.floor(x), math.floor(z), round(x), round(z), x.is_integer(), z.is_integer(), y,
                 self.look.in_range(x, y, z))
        if shown != self._shown:
            self._shown = shown
            first = self.body.stats.first_ticks or 0
            self.body.dispatch(self.look.view(x, y, z, m.reported_yaw, first + self.ticks))

    def hold(self, commands: Sequence[str], ticks: int) -> None:
        """A recovery's held commands (``move -1``, ``turn 0``...), for ``ticks`` ticks."""
        values = dict(c.split(" ", 1) for c in commands)
        self.command(float(values["turn"]) if "turn" in values else None,
                     float(values["move"]) if "move" in values else None)
        for _ in range(ticks - 1):
            self.command()

    def reaches_exit(self) -> bool:
        """Whether the walker is where an exit marker ends the mission (:func:`marker_reached`).
        Looked at only when it may be: the walker moves TICK_REACH a tick at most across, and the
        distance is never less than the distance across, so no tick on which it first comes within
        a tolerance is skipped (the float's rounding takes far less than a tick's reach)."""
        m = self.model
        if m.ticks < self._exit_check_at:
            return False
        if marker_reached(m.x, m.y, m.z, self.markers):
            return True
        gap = min(math.hypot(m.x - ex, m.z - ez) - tol for ex, _ey, ez, tol in self.markers)
        self._exit_check_at = m.ticks + max(0, math.floor(gap / TICK_REACH))
        return False

    def finish(self, picking_up: bool = False) -> None:
        """Jump the body to the walker, and look around from there. ``picking_up``: where the
        walker picks an item up; the body stands there until the game has picked it up too (its
        clock may still be short of the item's pickup delay)."""
        if self.at_body:
            return
        m = self.model
        box = tuple(m.box)
        until = (lambda obs: not LookAround(obs, self.body.ranges).within_pickup(box)) if picking_up else None
        self.body.jump(m.x, m.y, m.z, m.reported_yaw, self.ticks, self.start_cm + m.distance_cm, until)
        self.look = LookAround(self.body.obs, self.body.ranges)
        self.at_body = True
        self._shown = None


MOTIONS.register(MotionMode("continuous", Walking.of), builtin=True)
MOTIONS.register(MotionMode("teleport", Teleporting.of, looks_around=True), builtin=True)
