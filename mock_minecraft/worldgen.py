"""Builds a mission's world: the generator's layers, then the DrawingDecorator in document order.

Drawing follows Malmo's ``BlockDrawingHelper`` (``../shared/malmo/REFERENCE.md`` section 9): every
object in document order, in one go before the first tick. ``DrawItem`` spawns an item at the
block's centre; ``DrawCuboid`` first removes the items whose box meets the box between its corner
coordinates (strictly: the far row of cells and a cuboid one block thick remove nothing);
``DrawLine`` and ``DrawSphere`` remove, for each block they set, the items meeting the box of
half-width 0.5 around the block's corner; ``DrawBlock`` removes nothing, so an item it covers is
inside a block and is pushed out on the first ticks (``mock_minecraft.items``).

FlatWorldGenerator reads Minecraft 1.11's flat preset ``version;layers;biome;options``: layers
bottom-up from y=0, each ``[count*]block[:meta]`` (``countx`` before version 3), with numeric ids
or (``minecraft:``) names. An unreadable string falls back to the game's default preset, as the
game does. DefaultWorldGenerator and BiomeGenerator have no terrain model in the mock: they give
flat ground, bedrock at y=0, stone to y=59, dirt to y=62 and grass at y=63 (stand at y=64).
"""

from __future__ import annotations

import logging
import math
import random
import threading
from collections import OrderedDict
from typing import NamedTuple

from mock_minecraft.blocks import BlockRegistry, UnknownBlock
from mock_minecraft.inventory import item_stack
from mock_minecraft.jsonfmt import to_float32
from mock_minecraft.items import ITEM_HALF_WIDTH, ITEM_HEIGHT, Fall, ItemStore, fall_states
from mock_minecraft.mission import Handler, MissionRefused
from mock_minecraft.world import WORLD_HEIGHT, VoxelWorld

log = logging.getLogger("mock_minecraft.worldgen")

#: Generators the mock has no terrain for: they give DEFAULT_GROUND.
FLAT_GROUND_INSTEAD = ("DefaultWorldGenerator", "BiomeGenerator")
FLAT_DEFAULT = "3;minecraft:bedrock,2*minecraft:dirt,minecraft:grass;1;village"
DEFAULT_GROUND = "3;minecraft:bedrock,59*minecraft:stone,3*minecraft:dirt,minecraft:grass;1;"


def _layer(registry: BlockRegistry, text: str, version: int) -> tuple[int, int]:
    """One layer -> (count, block state); raises ValueError/UnknownBlock if unreadable."""
    count_text, _, block_text = text.rpartition("*" if version >= 3 else "x")
    count = int(count_text) if count_text else 1
    parts = block_text.split(":")
    if parts[0].isdigit():
        name, meta = registry.name_of_id(int(parts[0])), int(parts[1]) if len(parts) > 1 else 0
    elif parts[0] == "minecraft" and len(parts) > 1:
        name, meta = parts[1], int(parts[2]) if len(parts) > 2 else 0
    else:
        name, meta = parts[0], int(parts[1]) if len(parts) > 1 else 0
    return max(count, 0), registry.state(name, meta)


def flat_layers(registry: BlockRegistry, generator_string: str) -> list[int]:
    """Block state per y (from 0) of a flat preset string."""
    try:
        fields = generator_string.split(";")
        version = int(fields[0]) if len(fields) > 1 else 0
        layer_field = fields[1] if len(fields) > 1 else fields[0]
        layers: list[int] = []
        for text in layer_field.split(","):
            count, state = _layer(registry, text.strip(), version)
            layers += [state] * min(count, WORLD_HEIGHT - len(layers))
        return layers
    except (ValueError, IndexError, UnknownBlock) as exc:
        if generator_string == FLAT_DEFAULT:
            raise
        log.warning("flat generator string %r is unreadable (%s); using the default flat preset",
                    generator_string, exc)
        return flat_layers(registry, FLAT_DEFAULT)


#: Worlds already drawn, by (registry, world key): missions of one trial draw the same town.
_DRAWN: OrderedDict[tuple[int, str], tuple[VoxelWorld, tuple["PlacedItem", ...]]] = OrderedDict()
_DRAWN_MAX = 4
_DRAWN_LOCK = threading.Lock()


class PlacedItem(NamedTuple):
    """One DrawItem that the rest of the drawing left in the world, read once per drawing."""
    type: str
    colour: str | None
    variant: str | None
    x: int
    y: int
    z: int
    #: its place among the drawing's DrawItems, which seeds its pushes out of blocks
    index: int = 0
    #: its fall, worked out on the drawing (:func:`~mock_minecraft.items.fall_states`), or None
    fall: Fall | None = None

    def push_rng(self) -> random.Random:
        return random.Random(f"DrawItem {self.index}")

    def overlaps(self, x1: float, y1: float, z1: float, x2: float, y2: float, z2: float) -> bool:
        """Whether the item as drawn (its 0.25 box from the block's centre) meets the box, strictly."""
        x, y, z = self.x + 0.5, self.y + 0.5, self.z + 0.5
        return (x + ITEM_HALF_WIDTH > x1 and x - ITEM_HALF_WIDTH < x2 and y + ITEM_HEIGHT > y1 and y < y2
                and z + ITEM_HALF_WIDTH > z1 and z - ITEM_HALF_WIDTH < z2)


class WorldBuilder:
    """Applies a mission's generator and drawing objects to a new VoxelWorld.

    A drawing is worked out once per distinct world-defining XML (``key``, a digest of the
    generator and the DrawingDecorators): its blocks, and the DrawItems it leaves in the world
    with their falls. Each mission gets a copy of the blocks and spawns its own items (their ids
    and yaws come from the mission's random stream), which replay those falls.
    """

    def __init__(self, registry: BlockRegistry):
        self.registry = registry

    def build(self, generator: Handler, drawing: tuple[Handler, ...], items: ItemStore,
              key: str | None = None) -> VoxelWorld:
        world, placed = self._blocks(generator, drawing, key)
        for p in placed:
            # Malmo's placeItem: an item at the block's centre, motion 0, pickup delay 10 ticks
            items.spawn(item_stack(p.type, 1, p.colour, p.variant), p.x + 0.5, p.y + 0.5, p.z + 0.5, tick=0,
                        fall=p.fall, rng=None if p.fall else p.push_rng())
        return world

    def _blocks(self, generator: Handler, drawing: tuple[Handler, ...],
                key: str | None) -> tuple[VoxelWorld, tuple[PlacedItem, ...]]:
        """The blocks (a copy of the cached drawing for a ``key``), and the DrawItems to spawn,
        with a key with their falls worked out on the drawing."""
        if key is None:
            return self._draw(generator, drawing)
        slot = (id(self.registry), key)
        with _DRAWN_LOCK:
            drawn = _DRAWN.get(slot)
            if drawn is not None and drawn[0].registry is self.registry:
                _DRAWN.move_to_end(slot)
                return drawn[0].copy(), drawn[1]
        world, left = self._draw(generator, drawing)
        placed = tuple(p._replace(fall=fall_states(world, p.x + 0.5, p.y + 0.5, p.z + 0.5, p.push_rng()))
                       for p in left)
        with _DRAWN_LOCK:
            _DRAWN[slot] = (world, placed)
            while len(_DRAWN) > _DRAWN_MAX:
                _DRAWN.popitem(last=False)
        return world.copy(), placed

    def _draw(self, generator: Handler, drawing: tuple[Handler, ...]) -> tuple[VoxelWorld, tuple[PlacedItem, ...]]:
        """The world's blocks and the DrawItems left in it, drawing in document order."""
        if generator.tag == "FlatWorldGenerator":
            layers = flat_layers(self.registry, generator.attrs.get("generatorString", "3;7,2*3,2;1;village"))
        else:
            layers = flat_layers(self.registry, DEFAULT_GROUND)
        world = VoxelWorld(self.registry, layers)
        items = _Drawn()
        for obj in drawing:
            if obj.tag == "DrawItem":
                items.add(PlacedItem(obj.attrs.get("type", ""), obj.attrs.get("colour"), obj.attrs.get("variant"),
                                     obj.integer("x"), obj.integer("y"), obj.integer("z"), items.drawn))
                continue
            draw = getattr(self, f"_draw_{obj.tag}", None)
            # the others are named in the mission's "not simulated" line
            if draw is not None:
                draw(world, obj, items)
        if items.removed:
            log.info("drawing: %d of %d DrawItems removed by later cuboids, lines or spheres",
                     items.removed, items.drawn)
        return world, items.left()

    @classmethod
    def draws(cls, tag: str) -> bool:
        """Whether the mock draws this DrawingDecorator object (DrawEntity, for one, it does not)."""
        return tag == "DrawItem" or hasattr(cls, f"_draw_{tag}")

    def _block(self, obj: Handler, attr: str = "type") -> int:
        name = obj.attrs.get(attr, "")
        try:
            return self.registry.state(name, self.registry.meta_for_face(name, obj.attrs.get("face")))
        except UnknownBlock as exc:
            raise MissionRefused(f"<{obj.tag}>: {exc}") from None

    def _draw_DrawBlock(self, world: VoxelWorld, obj: Handler, items: _Drawn) -> None:
        world.set(obj.integer("x"), obj.integer("y"), obj.integer("z"), self._block(obj))

    _draw_DrawSign = _draw_DrawBlock
    _draw_DrawContainer = _draw_DrawBlock   # the block only; its contents are not modelled

    def _draw_DrawCuboid(self, world: VoxelWorld, obj: Handler, items: _Drawn) -> None:
        state = self._block(obj)
        x1, x2 = sorted((obj.integer("x1"), obj.integer("x2")))
        y1, y2 = sorted((obj.integer("y1"), obj.integer("y2")))
        z1, z2 = sorted((obj.integer("z1"), obj.integer("z2")))
        items.clear(x1, y1, z1, x2, y2, z2)     # the corners' box, not the cells'
        for x in range(x1, x2 + 1):
            for z in range(z1, z2 + 1):
                for y in range(max(y1, 0), min(y2, WORLD_HEIGHT - 1) + 1):
                    world.set(x, y, z, state)

    def _draw_DrawSphere(self, world: VoxelWorld, obj: Handler, items: _Drawn) -> None:
        state = self._block(obj)
        cx, cy, cz, r = (obj.integer(a) for a in ("x", "y", "z", "radius"))
        for x in range(cx - r, cx + r + 1):
            for y in range(cy - r, cy + r + 1):
                for z in range(cz - r, cz + r + 1):
                    if (x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2 <= r * r:
                        world.set(x, y, z, state)
                        items.clear_around(x, y, z)

    def _draw_DrawLine(self, world: VoxelWorld, obj: Handler, items: _Drawn) -> None:
        """Malmo's line: one block per step along the longest axis (float steps, Java rounding),
        plus a block where x and z both change so that the line stays 4-connected; ``steptype``
        for the blocks where y changes."""
        state = self._block(obj)
        step_state = self._block(obj, "steptype") if obj.attrs.get("steptype") else state
        a = [obj.integer(k) for k in ("x1", "y1", "z1")]
        b = [obj.integer(k) for k in ("x2", "y2", "z2")]
        steps = max(float(int(max(abs(to_float32(float(b[i] - a[i]))) for i in range(3)))), 1.0)
        d = [to_float32(to_float32(float(b[i] - a[i])) / steps) for i in range(3)]
        px, py, pz = a
        for s in range(int(steps) + 1):
            x, y, z = (math.floor(to_float32(a[i] + to_float32(s * d[i])) + 0.5) for i in range(3))
            items.clear_around(x, y, z)
            world.set(x, y, z, state if y == py else step_state)
            if x != px and z != pz:
                items.clear_around(x, y, pz)
                world.set(x, y, pz, state if y == py else step_state)
            px, py, pz = x, y, z


class _Drawn:
    """The DrawItems drawn so far, and which later objects removed."""

    def __init__(self) -> None:
        self.items: list[PlacedItem | None] = []
        self.removed = 0

    @property
    def drawn(self) -> int:
        return len(self.items)

    def add(self, item: PlacedItem) -> None:
        self.items.append(item)

    def clear(self, x1: float, y1: float, z1: float, x2: float, y2: float, z2: float) -> None:
        """Remove the items meeting the box (vanilla's ``getEntitiesWithinAABB``: strict)."""
        for i, item in enumerate(self.items):
            if item is not None and item.overlaps(x1, y1, z1, x2, y2, z2):
                self.items[i] = None
                self.removed += 1

    def clear_around(self, x: int, y: int, z: int) -> None:
        """What DrawLine and DrawSphere clear for a block: the box 0.5 around its corner."""
        if self.drawn - self.removed:
            self.clear(x - 0.5, y - 0.5, z - 0.5, x + 0.5, y + 0.5, z + 0.5)

    def left(self) -> tuple[PlacedItem, ...]:
        return tuple(item for item in self.items if item is not None)

