"""The voxel world: a flat column profile from the world generator plus the blocks drawn on it.

Blocks live in a dict keyed by one packed integer per position, so a lookup is one hash probe;
positions that still hold the generator's block are not stored at all, which keeps clearing air
above flat ground free.
"""

from __future__ import annotations

from math import ceil, floor

from mock_minecraft.blocks import SIDES, Box, BlockRegistry, BlockState

WORLD_HEIGHT = 256
_OFFSET = 1 << 25          # x and z are stored as x + _OFFSET in 26 bits (Minecraft's border is +-3e7)


def pack(x: int, y: int, z: int) -> int:
    """One dict key for a block position (y in 0..255)."""
    return ((x + _OFFSET) << 34) | ((z + _OFFSET) << 8) | y


def x_key(x: int) -> int:
    """The x part of ``pack`` (keys are ``x_key(x) | z_key(z) | y``)."""
    return (x + _OFFSET) << 34


def z_key(z: int) -> int:
    return (z + _OFFSET) << 8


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

    def copy(self) -> "VoxelWorld":
        """Another world with the same blocks (drawing a town takes far longer than copying it).

        The copy shares the blocks, and the collision-region cache, until a block of either
        changes (``set`` copies them first): copies of one drawing ask about the same regions
        (a town's settling items, the streets walked), and most never change a block."""
        other = VoxelWorld.__new__(VoxelWorld)
        other.registry, other.states, other.air = self.registry, self.states, self.air
        other.layers, other.edits = self.layers, self.edits
        other.version, other._regions = 0, self._regions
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
        key = pack(x, y, z)
        if state == self.layers[y]:
            self.edits.pop(key, None)
        else:
            self.edits[key] = state
        self.version += 1
        if self._regions:
            self._regions = {}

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
