"""Dropped item entities: falling, resting, merging, being picked up and despawning
(PHYSICS.md section 5).

Items sit in a spatial hash of 8 x 8 block columns so that "what is near the agent" costs a few
dict probes however many items the world holds. An item that has come to rest (on the ground,
no motion) is asleep: it costs nothing per tick until it is picked up or despawns, and its
observation fragment is cached. A drawn item's fall, worked out once per drawing (``Fall``), is
replayed: its state is applied when something looks at the item and at the ticks the fall needs
the store (a block entered, the end), not tick by tick.

An item inside a block is pushed out as vanilla's ``Entity.pushOutOfBlocks`` does, first thing in
each tick after gravity: towards the nearest face (west, east, north, south, up, a later face only
when strictly nearer) whose neighbour is not a full cube, up when none is free, by ``0.1 + 0.2 u``
added to that axis's motion, and that tick's move ignores blocks. A drawn item covered by a later
``DrawBlock`` therefore rises through the block and mostly lands on its top; but once its centre
has passed the top while its box is still in the block, the block tested is the air above, whose
west face is nearer than up: such an item pops off westwards and lands beside the block. The draw
``u`` comes from a generator of the item's own, seeded by its place in the drawing, so a drawing
settles the same way every time.

As vanilla ``EntityItem`` does every 25 ticks of its life and whenever it moves into another
block, an item merges with like stacks within 0.5 blocks sideways (the smaller stack joins the
larger, up to a full stack): that is how a NearbyEntities ``quantity`` above 1 comes about. A
resting item whose check found nothing stops checking; the items that come near it later check.
"""

from __future__ import annotations

import heapq
import random
from math import floor
from typing import NamedTuple

from mock_minecraft.inventory import Stack, max_stack
from mock_minecraft.jsonfmt import java_double, java_float, json_string, to_float32
from mock_minecraft.physics import FeetPosition, clip_y, move
from mock_minecraft.world import VoxelWorld

ITEM_HALF_WIDTH = 0.125
ITEM_HEIGHT = 0.25
ITEM_GRAVITY = 0.03999999910593033
DESPAWN_AGE = 6000
DRAW_ITEM_PICKUP_DELAY = 10
DROPPED_PICKUP_DELAY = 40
MERGE_EVERY = 25
MERGE_REACH = 0.5
CELL = 8
#: The faces an item inside a block is pushed towards, in vanilla's order: neighbour offset, the
#: motion axis and its sign, and which of the test point's offsets (0..1 in its block) gives the
#: face's distance (``flip``: 1 - offset).
PUSH_FACES = (((-1, 0, 0), 0, -1.0, False), ((1, 0, 0), 0, 1.0, True), ((0, 0, -1), 2, -1.0, False),
              ((0, 0, 1), 2, 1.0, True), ((0, 1, 0), 1, 1.0, True))
_PUSH_SCALE, _PUSH_BASE = to_float32(0.2), to_float32(0.1)


def _fall(world: VoxelWorld, box: list[float], m: list[float]) -> bool:
    """``move`` for a straight vertical motion (every drawn item's first ticks), the same numbers
    without the x and z passes: clipping x and z by 0 moves nothing. True when it landed."""
    dy = m[1]
    boxes = world.collision_boxes(box[0], box[1] + min(dy, 0.0), box[2], box[3], box[4] + max(dy, 0.0), box[5])
    clipped = clip_y(boxes, box, dy)
    box[1] += clipped
    box[4] += clipped
    if clipped != dy:
        m[1] = 0.0
        return dy < 0.0
    return False


def push_out_of_blocks(world: VoxelWorld, box: list[float], m: list[float], rng: random.Random) -> bool:
    """``Entity.pushOutOfBlocks`` at the box's centre: False when no block's collision box meets
    the item's box; otherwise the push is added to the motion ``m`` and True is returned (the
    tick's move then ignores blocks: vanilla's ``noClip``)."""
    if not world.collision_boxes(*box):
        return False
    x, y, z = (box[0] + box[3]) / 2.0, (box[1] + box[4]) / 2.0, (box[2] + box[5]) / 2.0
    bx, by, bz = floor(x), floor(y), floor(z)
    offsets = (x - bx, y - by, z - bz)
    axis, sign, best = 1, 1.0, float("inf")     # up, when no face is free
    states = world.states
    for (ox, oy, oz), face_axis, face_sign, flip in PUSH_FACES:
        distance = 1.0 - offsets[face_axis] if flip else offsets[face_axis]
        if distance < best and not states[world.get(bx + ox, by + oy, bz + oz)].blocks_push:
            axis, sign, best = face_axis, face_sign, distance
    # Java: rand.nextFloat() * 0.2F + 0.1F, in float arithmetic
    push = to_float32(to_float32(rng.getrandbits(24) / 16777216.0 * _PUSH_SCALE) + _PUSH_BASE)
    m[axis] += sign * push
    return True


#: An item's state after a tick: its box, its motion, whether it is on the ground.
ItemState = tuple[tuple[float, ...], tuple[float, float, float], bool]


class Fall(NamedTuple):
    """A drawn item's fall worked out once (see ``fall_states``): its state after each tick, and
    the ticks that need the item store (state indices): where it moves into another block (a
    merge check, as vanilla's, and a new filing if it was pushed sideways) and the last, after
    which it ticks as any other item."""
    states: tuple[ItemState, ...]
    moves: frozenset[int]
    events: tuple[int, ...]


class ItemEntity(FeetPosition):
    """One ``EntityItem``: a stack lying (or falling) in the world."""
    __slots__ = ("seq", "uuid", "stack", "box", "motion", "on_ground", "yaw", "pickable_at",
                 "despawn_at", "spawned_at", "cell", "_json", "removed", "merge_scheduled", "fall", "fall_at",
                 "fall_event", "rng")

    def __init__(self, seq: int, ident: str, stack: Stack, x: float, y: float, z: float,
                 yaw: float, spawned_at: int, pickup_delay: int):
        self.seq = seq
        self.uuid = ident
        self.stack = stack
        self.box = [x - ITEM_HALF_WIDTH, y, z - ITEM_HALF_WIDTH,
                    x + ITEM_HALF_WIDTH, y + ITEM_HEIGHT, z + ITEM_HALF_WIDTH]
        self.motion = [0.0, 0.0, 0.0]
        self.on_ground = False
        self.yaw = yaw
        self.pickable_at = spawned_at + pickup_delay
        self.despawn_at = spawned_at + DESPAWN_AGE
        self.spawned_at = spawned_at
        self.merge_scheduled = False
        self.cell = (0, 0)
        self._json: str | None = None
        self.removed = False
        #: Its first ticks' states, worked out before (a replayed fall), or None; the states
        #: applied so far, and the next of the fall's events.
        self.fall: Fall | None = None
        self.fall_at = 0
        self.fall_event = 0
        #: The generator of its pushes out of blocks (None: the store's).
        self.rng: random.Random | None = None

    @property
    def asleep(self) -> bool:
        return self.on_ground and self.motion == [0.0, 0.0, 0.0]

    def json(self) -> str:
        """The NearbyEntities object for this item (cached while it does not move)."""
        if self._json is None:
            s = self.stack
            m = self.motion
            extra = ""
            if s.colour:
                extra += f'"colour":{json_string(s.colour)},'
            if s.variant:
                extra += f'"variation":{json_string(s.variant)},'
            self._json = (
                f'{{"yaw":{java_float(self.yaw)},"x":{java_double(self.x)},"y":{java_double(self.y)},'
                f'"z":{java_double(self.z)},"pitch":0.0,"id":"{self.uuid}","motionX":{java_double(m[0])},'
                f'"motionY":{java_double(m[1])},"motionZ":{java_double(m[2])},{extra}'
                f'"quantity":{s.count},"name":{json_string(s.name)}}}')
        return self._json

    def json_changed(self) -> None:
        self._json = None

    def block(self) -> tuple[int, int, int]:
        return floor(self.x), floor(self.y), floor(self.z)

    def replay_to(self, now: int) -> bool:
        """A replayed fall's state after tick ``now``: the item store applies the states only when
        the item is looked at (or the fall needs it), not tick by tick. True if it changed."""
        states = self.fall.states  # type: ignore[union-attr]
        applied = min(max(now - self.spawned_at, 0), len(states))
        if applied == self.fall_at:
            return False
        self.fall_at = applied
        if applied:
            box, motion, self.on_ground = states[applied - 1]
            self.box[:] = box
            self.motion[:] = motion
        self.json_changed()
        return True

    def tick(self, world: VoxelWorld, rng: random.Random) -> None:
        """``EntityItem.onUpdate``: gravity, a push out of the block it is in (then no collision
        this tick), collision move, friction, a small bounce."""
        m = self.motion
        m[1] -= ITEM_GRAVITY
        if push_out_of_blocks(world, self.box, m, self.rng or rng):
            b = self.box
            b[0] += m[0]
            b[3] += m[0]
            b[1] += m[1]
            b[4] += m[1]
            b[2] += m[2]
            b[5] += m[2]
        elif m[0] == 0.0 and m[2] == 0.0:
            self.on_ground = _fall(world, self.box, m)
        else:
            result = move(world, self.box, m[0], m[1], m[2])
            result.stop_clipped(m)
            self.on_ground = result.on_ground
        friction = 0.98
        if self.on_ground:
            below = world.states[world.get(floor(self.x), floor(self.box[1]) - 1, floor(self.z))]
            friction = below.slipperiness * 0.98
        m[0] *= friction
        m[1] *= 0.98
        m[2] *= friction
        if self.on_ground:
            m[1] *= -0.5
        for axis in (0, 2):
            if -1e-4 < m[axis] < 1e-4:
                m[axis] = 0.0        # settle: vanilla's decay would take forever to reach 0
        if self.on_ground and -1e-9 < m[1] < 1e-9:
            m[1] = 0.0
        self.json_changed()


def fall_states(world: VoxelWorld, x: float, y: float, z: float, rng: random.Random,
                max_ticks: int = 100) -> Fall:
    """An item's state after each tick once let go at (x, y, z) with no motion, until it rests,
    its pushes out of blocks drawn from ``rng``. Nothing but the blocks acts on a falling item
    (it is picked up or merged only after it has landed), so every copy of a drawn world can
    replay its drawn items' falls instead of working them out again."""
    item = ItemEntity(0, "", None, x, y, z, 0.0, 0, 0)  # type: ignore[arg-type]
    states: list[ItemState] = []
    moves, block = set(), item.block()
    for k in range(max_ticks):
        item.tick(world, rng)
        states.append((tuple(item.box), (item.motion[0], item.motion[1], item.motion[2]), item.on_ground))
        if item.block() != block:
            block = item.block()
            moves.add(k)
        if item.asleep:
            break
    return Fall(tuple(states), frozenset(moves), tuple(sorted(moves | {len(states) - 1})))


def uuid4_text(bits: int) -> str:
    """``str(uuid.UUID(int=bits, version=4))``, without building the UUID (a town draws
    hundreds of items per mission)."""
    bits = (bits & ~(0xC000 << 48) | 0x8000 << 48) & ~(0xF000 << 64) | 4 << 76
    h = f"{bits:032x}"
    return f"{h[:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:]}"


class ItemStore:
    """All item entities of one world, hashed by 8 x 8 columns, in spawn order."""

    def __init__(self, seed: str = "") -> None:
        self.cells: dict[tuple[int, int], dict[int, ItemEntity]] = {}
        self.awake: dict[int, ItemEntity] = {}
        self._despawn: list[tuple[int, int, ItemEntity]] = []
        self._merge_checks: list[tuple[int, int, ItemEntity]] = []
        self._rng = random.Random(seed)
        self._seq = 0
        self.count = 0
        #: (tick, seq, item): when a replayed fall next needs the store (see ``Fall``).
        self._fall_events: list[tuple[int, int, ItemEntity]] = []
        self._falling = 0            # items whose fall is replayed
        self._now = 0                # the last tick run: what a replayed fall is looked at as of

    def spawn(self, stack: Stack, x: float, y: float, z: float, tick: int,
              pickup_delay: int = DRAW_ITEM_PICKUP_DELAY,
              motion: tuple[float, float, float] = (0.0, 0.0, 0.0),
              fall: Fall | None = None, rng: random.Random | None = None) -> ItemEntity:
        """A new item; ``fall`` replays its first ticks, ``rng`` draws its pushes out of blocks
        (None: the store's generator)."""
        self._seq += 1
        ident = uuid4_text(self._rng.getrandbits(128))
        yaw = to_float32(self._rng.random() * 360.0)
        item = ItemEntity(self._seq, ident, stack, x, y, z, yaw, tick, pickup_delay)
        item.motion[:] = motion
        item.rng = rng
        if fall is not None and fall.states:
            item.fall = fall
            self._falling += 1
            self._schedule_fall_event(item)
        self._place(item)
        self.awake[item.seq] = item
        heapq.heappush(self._despawn, (item.despawn_at, item.seq, item))
        self._schedule_merge_check(item, tick)
        self.count += 1
        return item

    def _schedule_fall_event(self, item: ItemEntity) -> None:
        fall = item.fall
        assert fall is not None
        heapq.heappush(self._fall_events, (item.spawned_at + fall.events[item.fall_event] + 1, item.seq, item))

    def _schedule_merge_check(self, item: ItemEntity, after: int) -> None:
        """Queue the item's next 25-tick check (ticks spawned_at + 25k) after tick ``after``."""
        if not item.merge_scheduled:
            due = after + MERGE_EVERY - (after - item.spawned_at) % MERGE_EVERY
            item.merge_scheduled = True
            heapq.heappush(self._merge_checks, (due, item.seq, item))

    def _merge_nearby(self, item: ItemEntity, tick: int) -> bool:
        """``searchForOtherItemsNearby``: join like stacks within reach; True if any merged."""
        b = item.box
        x0, x1, z0, z1 = b[0] - MERGE_REACH, b[3] + MERGE_REACH, b[2] - MERGE_REACH, b[5] + MERGE_REACH
        y0, y1 = b[1], b[4]
        name, meta = item.stack.name, item.stack.meta
        # neither box nor kind changes while merging: test them once, before the ordering
        others = [o for o in self.near(x0, x1, z0, z1)
                  if o.stack.name == name and o.stack.meta == meta and o is not item
                  and (ob := o.box)[3] > x0 and ob[0] < x1 and ob[4] > y0 and ob[1] < y1
                  and ob[5] > z0 and ob[2] < z1]
        if not others:
            return False
        others.sort(key=lambda o: o.seq)
        merged = False
        for other in others:
            if item.removed:
                break
            if other.removed:
                continue
            small, big = (item, other) if item.stack.count <= other.stack.count else (other, item)
            if small.stack.count + big.stack.count > max_stack(big.stack.name):
                continue
            big.stack.count += small.stack.count
            big.pickable_at = max(big.pickable_at, small.pickable_at)
            if small.despawn_at > big.despawn_at:           # the merged stack keeps the younger age
                big.despawn_at = small.despawn_at
                heapq.heappush(self._despawn, (big.despawn_at, big.seq, big))
            big.json_changed()
            self.remove(small)
            self._schedule_merge_check(big, tick)            # a bigger stack may join others
            merged = True
        return merged

    def _place(self, item: ItemEntity) -> None:
        item.cell = (floor(item.x) // CELL, floor(item.z) // CELL)
        self.cells.setdefault(item.cell, {})[item.seq] = item

    def _unfile(self, item: ItemEntity) -> None:
        cell = self.cells.get(item.cell)
        if cell is not None:
            cell.pop(item.seq, None)
            if not cell:
                del self.cells[item.cell]

    def _refile(self, item: ItemEntity) -> None:
        """File an item that has moved under the cell it is in now."""
        if (floor(item.x) // CELL, floor(item.z) // CELL) != item.cell:
            self._unfile(item)
            self._place(item)

    def _replay(self, item: ItemEntity, now: int) -> None:
        """Apply a replayed fall's state and file the item where it is now (the fall's events
        include every block it enters, so it is filed anew before it can be in another cell)."""
        if item.replay_to(now):
            self._refile(item)

    def _fall_over(self, item: ItemEntity) -> None:
        item.fall = None
        self._falling -= 1

    def remove(self, item: ItemEntity) -> None:
        if item.removed:
            return
        item.removed = True
        if item.fall is not None:
            self._fall_over(item)
        self._unfile(item)
        self.awake.pop(item.seq, None)
        self.count -= 1

    def near(self, minx: float, maxx: float, minz: float, maxz: float) -> list[ItemEntity]:
        """Every item whose box may overlap the x/z rectangle (callers filter exactly), unsorted.
        Items are filed by the cell of their centre, so the rectangle is padded by an item's
        half-width: an item centred just across a cell border can still reach into it."""
        found: list[ItemEntity] = []
        cells = self.cells
        pad = ITEM_HALF_WIDTH
        for cx in range(floor(minx - pad) // CELL, floor(maxx + pad) // CELL + 1):
            for cz in range(floor(minz - pad) // CELL, floor(maxz + pad) // CELL + 1):
                cell = cells.get((cx, cz))
                if cell:
                    found.extend(cell.values())
        if self._falling:
            for item in found:
                if item.fall is not None:
                    self._replay(item, self._now)
        return found

    def tick(self, world: VoxelWorld, tick: int) -> None:
        """Advance falling items one tick, merge, then despawn those that reached their age."""
        self._now = tick
        moved: list[ItemEntity] = []
        if self.awake:
            for item in list(self.awake.values()):
                if item.fall is not None:       # replayed: see below
                    continue
                old_block = item.block()
                item.tick(world, self._rng)
                self._refile(item)
                if item.block() != old_block:
                    moved.append(item)
                if item.asleep:
                    del self.awake[item.seq]
        events = self._fall_events
        while events and events[0][0] <= tick:
            _, _, item = heapq.heappop(events)
            if item.removed or item.fall is None:
                continue
            fall = item.fall
            self._replay(item, tick)
            k = fall.events[item.fall_event]
            if k in fall.moves:
                moved.append(item)
            if k == len(fall.states) - 1:       # the fall is over: it ticks as any item from now
                self._fall_over(item)
                if item.asleep:
                    del self.awake[item.seq]
            else:
                item.fall_event += 1
                self._schedule_fall_event(item)
        moved.sort(key=lambda item: item.seq)
        for item in moved:
            if not item.removed:
                self._merge_nearby(item, tick)
        checks = self._merge_checks
        while checks and checks[0][0] <= tick:
            _, _, item = heapq.heappop(checks)
            item.merge_scheduled = False
            if not item.removed and (self._merge_nearby(item, tick) or not item.asleep):
                self._schedule_merge_check(item, tick)
        despawn = self._despawn
        while despawn and despawn[0][0] <= tick:
            _, _, item = heapq.heappop(despawn)
            if item.despawn_at <= tick:
                self.remove(item)
