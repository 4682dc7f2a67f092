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
  last look-around; when the model nears the edge of what that covers, the body jumps there
  (``tp``) and looks around again. So it sees what walking would see, tick by tick, stops where the
  walker would stop, and takes its time and distance: a teleport run is a walk, fast-forwarded.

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
from harness.agent.walker_model import WalkerModel
from clt_world.blocks import collision_boxes
from harness.registry import MOTIONS

Point = tuple[float, float]

#: How far the model may move in a tick, at most: a jump comes before it could leave the view.
TICK_REACH = 0.35
STEP_HEIGHT = 0.6          # what a walking body steps up onto
BODY_HEIGHT = 1.8


@lru_cache(maxsize=4096)
def obstacles(feet: str, head: str) -> tuple[tuple[float, float, float, float], ...]:
    """The footprints (x0, z0, x1, z1 within the column) of what stops a walking body (0..1.8 up
    from its feet) among a column's blocks at its feet and at head height: at the feet what
    reaches higher than a step (0.6), at head height what reaches below its top (1.8)."""
    out = [(b[0], b[2], b[3], b[5]) for b in collision_boxes(feet) if b[4] > STEP_HEIGHT] if feet else []
    out += [(b[0], b[2], b[3], b[5]) for b in collision_boxes(head) if b[1] < BODY_HEIGHT - 1.0] if head else []
    return tuple(out)


class WalkerObstacles:
    """What stops a walking body, column by column, as the block map knows it; kept until the map
    changes (the walker's model asks about the same few columns tick after tick)."""

    def __init__(self, bmap: BlockMap):
        self.bmap = bmap
        self._footprints: dict[tuple[int, int], tuple] = {}      # column -> what is in the way there
        self._clear_regions: dict[tuple[int, int, int, int], bool] = {}   # columns x0, x1, z0, z1 -> none in the way
        self._read_at = (-1, -1)            # the block map's versions they were read at

    def in_the_way(self, x: int, z: int) -> tuple[tuple[float, float, float, float], ...]:
        """What stops the walker in column (x, z): the boxes of the blocks seen at its feet (those
        too high to step onto) and at head height; a column not seen yet, whole if blocked."""
        self._check_versions()
        bmap = self.bmap
        found = self._footprints.get((x, z))
        if found is None:
            i = bmap.index(x + 0.5, z + 0.5)
            seen = None if i is None else bmap.seen_blocks(i)
            if seen is None:
                found = () if i is not None and bmap.open[i] else ((x, z, x + 1.0, z + 1.0),)
            else:
                found = tuple((x + a, z + b, x + c, z + d) for a, b, c, d in obstacles(*seen))
            self._footprints[(x, z)] = found
        return found

    def clear(self, x0: int, x1: int, z0: int, z1: int) -> bool:
        """Whether nothing stops the walker in columns x0..x1 by z0..z1 (a region's answer is kept
        while the block map stays the same: the walker sweeps the same few columns for ticks)."""
        self._check_versions()
        key = (x0, x1, z0, z1)
        found = self._clear_regions.get(key)
        if found is None:
            found = self._clear_regions[key] = not any(
                self.in_the_way(x, z) for x in range(x0, x1 + 1) for z in range(z0, z1 + 1))
        return found

    def _check_versions(self) -> None:
        """Forget what is in the way where once the block map has changed."""
        bmap = self.bmap
        versions = (bmap.version, bmap.blocks_version)
        if versions != self._read_at:
            self._footprints.clear()
            self._clear_regions.clear()
            self._read_at = versions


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
    """One entry of the motion registry: ``start(body, block_map, exits, ground_y,
    turn_speed_degs)`` gives the leg's :class:`Motion`; ``looks_around``: the mission's
    observation ranges are widened so that the body's look-around covers what a walker would see
    on the way (:mod:`harness.agent.views`)."""
    name: str
    start: Callable[[Body, BlockMap, Sequence[tuple[float, float, float]], float, float], Motion]
    looks_around: bool = False


class Walking:
    """``continuous``: the commands go to the game."""

    def __init__(self, body: Body):
        self.body = body

    @classmethod
    def of(cls, body: Body, bmap: BlockMap, exits: Sequence[tuple[float, float, float]], ground_y: float,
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

    def __init__(self, body: Body, bmap: BlockMap, exits: Sequence[tuple[float, float, float]],
                 ground_y: float, turn_speed_degs: float):
        self.body, self.bmap, self.exits, self.ground_y = body, bmap, tuple(exits), ground_y
        self.start_ticks, self.start_cm = body.ticks, body.stats.distance_cm
        x, z = body.position
        self.model = WalkerModel.at(x, z, body.yaw, turn_speed_degs)
        self.look = LookAround(body.obs, body.ranges)
        self.at_body = True            # the body stands where the model is
        self._shown: tuple | None = None
        self._exit_check_at = 0
        self.obstacles = WalkerObstacles(bmap)

    @classmethod
    def of(cls, body: Body, bmap: BlockMap, exits: Sequence[tuple[float, float, float]], ground_y: float,
           turn_speed_degs: float) -> Teleporting:
        """The body's walker: made on the mission's first leg, kept for the next ones."""
        if body.walker is None:
            body.walker = cls(body, bmap, exits, ground_y, turn_speed_degs)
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
        m.tick(self.obstacles.in_the_way, self.obstacles.clear)
        self.body.stats.path_blocks += math.hypot(m.x - x, m.z - z)    # the path walked, as walking counts it
        self.at_body = False
        limit = self.body.time_limit_ticks
        if self.reaches_exit() or (limit is not None and self.ticks >= limit):
            self.finish()            # the mission ends there, as the walker's would (MissionOver)
        elif not self.look.settled:
            self.finish()            # in step with the game while something moves
        elif self.look.within_pickup(m.x0, m.x1, m.z0, m.z1):
            self.finish(picking_up=True)   # the body picks it up, and the next views are without it
        x, z = m.x, m.z
        # what a view depends on: the grid window (the floored position), the items in range,
        # and where the lookups place it (they change at whole and half blocks)
        shown = (math.floor(x), math.floor(z), round(x), round(z), x.is_integer(), z.is_integer(),
                 self.look.in_range(x, self.ground_y, z))
        if shown != self._shown:
            self._shown = shown
            first = self.body.stats.first_ticks or 0
            self.body.dispatch(self.look.view(x, self.ground_y, z, m.reported_yaw, first + self.ticks))

    def hold(self, commands: Sequence[str], ticks: int) -> None:
        """A recovery's held commands (``move -1``, ``turn 0``...), for ``ticks`` ticks."""
        values = dict(c.split(" ", 1) for c in commands)
        self.command(float(values["turn"]) if "turn" in values else None,
                     float(values["move"]) if "move" in values else None)
        for _ in range(ticks - 1):
            self.command()

    def reaches_exit(self) -> bool:
        """Whether the walker is within an exit marker's tolerance (the mission ends there);
        looked at only when it may be, as it moves TICK_REACH a tick at most."""
        if self.model.ticks < self._exit_check_at:
            return False
        x, z = self.position
        gap = min(math.hypot(x - ex, z - ez) - tol for ex, ez, tol in self.exits)
        self._exit_check_at = self.model.ticks + max(0, math.floor(gap / TICK_REACH))
        return gap <= 0.0

    def finish(self, picking_up: bool = False) -> None:
        """Jump the body to the walker, and look around from there. ``picking_up``: where the
        walker picks an item up; the body stands there until the game has picked it up too (its
        clock may still be short of the item's pickup delay)."""
        if self.at_body:
            return
        m = self.model
        box = (m.x0, m.x1, m.z0, m.z1)
        until = (lambda obs: not LookAround(obs, self.body.ranges).within_pickup(*box)) if picking_up else None
        self.body.jump(m.x, self.ground_y, m.z, m.reported_yaw, self.ticks, self.start_cm + m.walked_cm, until)
        self.look = LookAround(self.body.obs, self.body.ranges)
        self.at_body = True
        self._shown = None


MOTIONS.register(MotionMode("continuous", Walking.of), builtin=True)
MOTIONS.register(MotionMode("teleport", Teleporting.of, looks_around=True), builtin=True)
