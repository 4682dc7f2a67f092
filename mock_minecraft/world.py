"""The voxel world: a flat column profile from the world generator plus the blocks drawn on it.

Blocks live in a dict keyed by one packed integer per position, so a lookup is one hash probe;
positions that still hold the generator's block are not stored at all, which keeps clearing air
above flat ground free. For the Grid observation, which reads a box of blocks every step, the
same blocks are also laid out in a dense table over the box that holds every drawn block
(:class:`DenseBlocks`), so a row of the box is one slice.
"""

from __future__ import annotations

import copy
from array import array
from collections.abc import Iterable
from math import ceil, floor

from mock_minecraft.blocks import SIDES, Box, BlockRegistry, BlockState

WORLD_HEIGHT = 256
_OFFSET = 1 << 25          # x and z are stored as x + _OFFSET in 26 bits (Minecraft's border is +-3e7)


def pack(x: int, y: int, z: int) -> int:
    """One dict key for a block position (y in 0..255)."""
    return ((x + _OFFSET) << 34) | ((z + _OFFSET) << 8) | y


def unpack_all(keys: Iterable[int]) -> tuple[list[int], list[int], list[int]]:
    """The x, y and z of ``pack`` keys, as three lists (one pass each: tens of thousands at once)."""
    keys = list(keys)
    mask = (1 << 26) - 1
    return ([(k >> 34) - _OFFSET for k in keys], [k & 255 for k in keys],
            [((k >> 8) & mask) - _OFFSET for k in keys])


def x_key(x: int) -> int:
    """The x part of ``pack`` (keys are ``x_key(x) | z_key(z) | y``)."""
    return (x + _OFFSET) << 34


def z_key(z: int) -> int:
    return (z + _OFFSET) << 8


class DenseBlocks:
    """The world's blocks as one flat table over the bounding box of its drawn blocks (y, then z,
    then x), built on first use. Copies of a world share it as they share its blocks; a copy
    whose blocks change gets its own. Blocks set outside it later are read from the dict."""

    def __init__(self) -> None:
        self.table: array | None = None
        self.x0 = self.z0 = self.y0 = self.nx = self.nz = self.ny = 0
        #: no block differs from its layer's outside the table (false once one is set there)
        self.complete = True

    def copy(self) -> "DenseBlocks":
        other = copy.copy(self)
        if self.table is not None:
            other.table = array("I", self.table)
        return other

    def build(self, edits: dict[int, int], layers: list[int]) -> None:
        if not edits:
            self.table, self.ny = array("I"), 0
            return
        xs, ys, zs = unpack_all(edits)
        self.x0, self.z0, self.y0 = min(xs), min(zs), min(ys)
        self.nx, self.nz, self.ny = max(xs) - self.x0 + 1, max(zs) - self.z0 + 1, max(ys) - self.y0 + 1
        layer = self.nx * self.nz
        table = array("I")
        for y in range(self.y0, self.y0 + self.ny):
            table.extend(array("I", [layers[y]]) * layer)
        x0, y0, z0, nx, nz = self.x0, self.y0, self.z0, self.nx, self.nz
        for x, y, z, state in zip(xs, ys, zs, edits.values()):      # index(), inline: ~50k blocks a town
            table[((y - y0) * nz + z - z0) * nx + x - x0] = state
        self.table = table

    def index(self, x: int, y: int, z: int) -> int:
        """Where block (x, y, z), which lies inside the table, is in it."""
        return ((y - self.y0) * self.nz + z - self.z0) * self.nx + x - self.x0

    def covers(self, x0: int, x1: int, z0: int, z1: int) -> bool:
        return self.x0 <= x0 and x1 < self.x0 + self.nx and self.z0 <= z0 and z1 < self.z0 + self.nz

    def inside(self, x: int, y: int, z: int) -> bool:
        return self.covers(x, x, z, z) and self.y0 <= y < self.y0 + self.ny

    def set(self, x: int, y: int, z: int, state: int) -> None:
        """One block changed (the world's own dict has it: a block outside the table is read there)."""
        if self.table is None:
            return
        if self.inside(x, y, z):
            self.table[self.index(x, y, z)] = state
        else:
            self.complete = False


class VoxelWorld:
    """Block states by integer position; everything outside y 0..255 is air."""

    def __init__(self, registry: BlockRegistry, layers: list[int]):
        self.registry = registry
        self.states: list[BlockState] = registry.states
        self.air = registry.air
        self.layers = (list(layers) + [self.air] * WORLD_HEIGHT)[:WORLD_HEIGHT]
        self.edits: dict[int, int] = {}
        self._shared = False        # the blocks are another world's too (see ``copy``)
        #: Bumped on every block change, so observation caches know when to rebuild.
        self.version = 0
        self._regions: dict[tuple[int, ...], list[Box]] = {}
        self._dense = DenseBlocks()

    def copy(self) -> "VoxelWorld":
        """Another world with the same blocks (drawing a town takes far longer than copying it).

        The copy shares the blocks, and the collision-region cache, until a block of either
        changes (``set`` copies them first): copies of one drawing ask about the same regions
        (a town's settling items, the streets walked), and most never change a block."""
        other = VoxelWorld.__new__(VoxelWorld)
        other.registry, other.states, other.air = self.registry, self.states, self.air
        other.layers, other.edits = self.layers, self.edits
        other.version, other._regions, other._dense = 0, self._regions, self._dense
        self._shared = other._shared = True
        return other

    def get(self, x: int, y: int, z: int) -> int:
        if not 0 <= y < WORLD_HEIGHT:
            return self.air
        return self.edits.get(((x + _OFFSET) << 34) | ((z + _OFFSET) << 8) | y, self.layers[y])

    def name_at(self, x: int, y: int, z: int) -> str:
        return self.states[self.get(x, y, z)].name

    def set(self, x: int, y: int, z: int, state: int) -> None:
        if not 0 <= y < WORLD_HEIGHT:
            return
        if self._shared:
            self.layers, self.edits, self._shared = list(self.layers), dict(self.edits), False
            self._dense = self._dense.copy()
        key = pack(x, y, z)
        if state == self.layers[y]:
            self.edits.pop(key, None)
        else:
            self.edits[key] = state
        self._dense.set(x, y, z, state)
        self.version += 1
        if self._regions:
            self._regions = {}

    def box_states(self, x0: int, x1: int, y0: int, y1: int, z0: int, z1: int) -> list[int]:
        """The states of a box of blocks (bounds inclusive), x fastest, then z, then y: the
        order of Malmo's Grid."""
        dense = self._dense
        if dense.table is None:
            dense.build(self.edits, self.layers)
        table = dense.table
        width, rows = x1 - x0 + 1, z1 - z0 + 1
        covered = dense.covers(x0, x1, z0, z1)
        out: list[int] = []
        for y in range(y0, y1 + 1):
            if not 0 <= y < WORLD_HEIGHT:
                out.extend([self.air] * (width * rows))
            elif covered and dense.y0 <= y < dense.y0 + dense.ny:
                i = dense.index(x0, y, z0)
                for _ in range(rows):
                    out.extend(table[i:i + width])
                    i += dense.nx
            elif covered and dense.complete:    # no block is drawn at this height
                out.extend([self.layers[y]] * (width * rows))
            else:
                out.extend(self.get(x, y, z) for z in range(z0, z1 + 1) for x in range(x0, x1 + 1))
        return out

    def top_solid_y(self, x: int, z: int) -> int:
        """The y of the highest block with a collision box in column (x, z), or -1."""
        for y in range(WORLD_HEIGHT - 1, -1, -1):
            if self.states[self.get(x, y, z)].boxes:
                return y
        return -1

    def _connected_boxes(self, x: int, y: int, z: int, state: BlockState) -> tuple[Box, ...]:
        rule = state.connect
        boxes = [rule.post]
        for side, (dx, dz) in SIDES.items():
            if self.registry.connects(rule, self.states[self.get(x + dx, y, z + dz)]):
                boxes.append(rule.arms[side])
        return tuple(boxes)

    def collision_boxes(self, minx: float, miny: float, minz: float,
                        maxx: float, maxy: float, maxz: float) -> list[Box]:
        """World-space collision boxes that overlap the given box (strictly, as vanilla tests).

        Blocks one below the box are looked at too: a fence or wall there reaches 0.5 higher.
        The boxes of a block region are cached until the world changes: a walking player asks
        about the same few regions tick after tick.
        """
        region = (floor(minx), ceil(maxx), max(floor(miny) - 1, 0), min(ceil(maxy), WORLD_HEIGHT),
                  floor(minz), ceil(maxz))
        boxes = self._regions.get(region)
        if boxes is None:
            if len(self._regions) >= 4096:
                self._regions.clear()
            boxes = self._regions[region] = self._region_boxes(*region)
        return [b for b in boxes
                if b[3] > minx and b[0] < maxx and b[4] > miny and b[1] < maxy and b[5] > minz and b[2] < maxz]

    def _region_boxes(self, x_lo: int, x_hi: int, y_lo: int, y_hi: int, z_lo: int, z_hi: int) -> list[Box]:
        found: list[Box] = []
        states = self.states
        edits = self.edits
        layers = self.layers
        for x in range(x_lo, x_hi):
            kx = x_key(x)
            for z in range(z_lo, z_hi):
                kxz = kx | z_key(z)
                for y in range(y_lo, y_hi):
                    state = states[edits.get(kxz | y, layers[y])]
                    boxes = state.boxes
                    if not boxes:
                        continue
                    if state.connect is not None:
                        boxes = self._connected_boxes(x, y, z, state)
                    found.extend((bx0 + x, by0 + y, bz0 + z, bx1 + x, by1 + y, bz1 + z)
                                 for bx0, by0, bz0, bx1, by1, bz1 in boxes)
        return found

    def touching(self, minx: float, miny: float, minz: float,
                 maxx: float, maxy: float, maxz: float) -> list[tuple[int, int, int, BlockState]]:
        """The blocks Malmo counts as touched by a box: every cell the box grown by 0.001 reaches
        (``PositionHelper.getTouchingBlocks``), so the block underfoot counts."""
        cells = []
        for x in range(floor(minx - 0.001), floor(maxx + 0.001) + 1):
            for y in range(floor(miny - 0.001), floor(maxy + 0.001) + 1):
                for z in range(floor(minz - 0.001), floor(maxz + 0.001) + 1):
                    cells.append((x, y, z, self.states[self.get(x, y, z)]))
        return cells
