"""Minecraft 1.11.2 entity movement against block collision boxes (../shared/minecraft/PHYSICS.md).

An entity is an axis-aligned box kept as a 6-list ``[minX, minY, minZ, maxX, maxY, maxZ]``; as in
vanilla the box, not the centre, is the state, so a box that was stopped by a face stays exactly on
it. A move clips y first, then x, then z, each against every box independently (so a diagonal
walk into a wall slides along it), then tries a step of up to ``step_height`` if a horizontal
component was stopped on the ground.
"""

from __future__ import annotations

from dataclasses import dataclass

from mock_minecraft.blocks import Box
from mock_minecraft.world import VoxelWorld

GRAVITY = 0.08
VERTICAL_DRAG = 0.9800000190734863


class FeetPosition:
    """The position Minecraft reports for an entity box: x and z at its centre, y at its bottom."""

    __slots__ = ()
    box: list[float]

    @property
    def x(self) -> float:
        return (self.box[0] + self.box[3]) / 2.0

    @property
    def y(self) -> float:
        return self.box[1]

    @property
    def z(self) -> float:
        return (self.box[2] + self.box[5]) / 2.0


@dataclass(slots=True)
class MoveResult:
    """What ``move`` did: the distances actually moved and which axes were stopped."""
    dx: float
    dy: float
    dz: float
    hit_x: bool
    hit_y: bool
    hit_z: bool
    on_ground: bool
    #: The vertical clip that vanilla feeds to fall damage (the drop after a step, else dy).
    fall_dy: float

    def stop_clipped(self, motion: list[float]) -> None:
        """Zero the motion along every axis the move was stopped on (vanilla ``Entity.move``)."""
        if self.hit_x:
            motion[0] = 0.0
        if self.hit_z:
            motion[2] = 0.0
        if self.hit_y:
            motion[1] = 0.0


# clip_y, clip_x and clip_z are vanilla's calculate{Y,X,Z}Offset, written out per axis on purpose:
# they are the innermost loop of a tick (every nearby box, every move), kept free of indexing.
def clip_y(boxes: list[Box], box: list[float], dy: float) -> float:
    ex0, ey0, ez0, ex1, ey1, ez1 = box
    for x0, y0, z0, x1, y1, z1 in boxes:
        if x1 > ex0 and x0 < ex1 and z1 > ez0 and z0 < ez1:
            if dy > 0.0 and ey1 <= y0:
                if y0 - ey1 < dy:
                    dy = y0 - ey1
            elif dy < 0.0 and ey0 >= y1:
                if y1 - ey0 > dy:
                    dy = y1 - ey0
    return dy


def clip_x(boxes: list[Box], box: list[float], dx: float) -> float:
    ex0, ey0, ez0, ex1, ey1, ez1 = box
    for x0, y0, z0, x1, y1, z1 in boxes:
        if y1 > ey0 and y0 < ey1 and z1 > ez0 and z0 < ez1:
            if dx > 0.0 and ex1 <= x0:
                if x0 - ex1 < dx:
                    dx = x0 - ex1
            elif dx < 0.0 and ex0 >= x1:
                if x1 - ex0 > dx:
                    dx = x1 - ex0
    return dx


def clip_z(boxes: list[Box], box: list[float], dz: float) -> float:
    ex0, ey0, ez0, ex1, ey1, ez1 = box
    for x0, y0, z0, x1, y1, z1 in boxes:
        if x1 > ex0 and x0 < ex1 and y1 > ey0 and y0 < ey1:
            if dz > 0.0 and ez1 <= z0:
                if z0 - ez1 < dz:
                    dz = z0 - ez1
            elif dz < 0.0 and ez0 >= z1:
                if z1 - ez0 > dz:
                    dz = z1 - ez0
    return dz


def offset(box: list[float], dx: float, dy: float, dz: float) -> list[float]:
    return [box[0] + dx, box[1] + dy, box[2] + dz, box[3] + dx, box[4] + dy, box[5] + dz]


def swept(box: list[float], dx: float, dy: float, dz: float) -> tuple[float, ...]:
    """The box stretched along (dx, dy, dz): the region a move can touch."""
    return (box[0] + min(dx, 0.0), box[1] + min(dy, 0.0), box[2] + min(dz, 0.0),
            box[3] + max(dx, 0.0), box[4] + max(dy, 0.0), box[5] + max(dz, 0.0))


def _clip_xyz(boxes: list[Box], box: list[float], dx: float, dy: float, dz: float):
    dy = clip_y(boxes, box, dy)
    box = offset(box, 0.0, dy, 0.0)
    dx = clip_x(boxes, box, dx)
    box = offset(box, dx, 0.0, 0.0)
    dz = clip_z(boxes, box, dz)
    return dx, dy, dz, offset(box, 0.0, 0.0, dz)


def _try_step(boxes: list[Box], start: list[float], dx: float, dz: float, step_height: float):
    """Vanilla's two step-up variants; returns (dx, dz, net dy, drop, box) of the better one."""
    wide = list(swept(start, dx, 0.0, dz))
    variants = []
    for ceiling_box in (wide, start):       # rise limited over the swept area, or the footprint
        rise = clip_y(boxes, ceiling_box, step_height)
        box = offset(start, 0.0, rise, 0.0)
        sx = clip_x(boxes, box, dx)
        box = offset(box, sx, 0.0, 0.0)
        sz = clip_z(boxes, box, dz)
        variants.append((sx, sz, rise, offset(box, 0.0, 0.0, sz)))
    a, b = variants
    sx, sz, rise, box = a if a[0] * a[0] + a[1] * a[1] > b[0] * b[0] + b[1] * b[1] else b
    drop = clip_y(boxes, box, -rise)
    return sx, sz, rise + drop, drop, offset(box, 0.0, drop, 0.0)


def _sneak_limit(world: VoxelWorld, box: list[float], dx: float, dz: float, step_height: float):
    """Shrink a sneaking move in 0.05 steps while it would leave all support (no drop > 0.6)."""
    def unsupported(ox: float, oz: float) -> bool:
        probe = offset(box, ox, -step_height, oz)
        return not world.collision_boxes(*probe)

    def shrink(v: float) -> float:
        return 0.0 if -0.05 <= v < 0.05 else (v - 0.05 if v > 0.0 else v + 0.05)

    while dx != 0.0 and unsupported(dx, 0.0):
        dx = shrink(dx)
    while dz != 0.0 and unsupported(0.0, dz):
        dz = shrink(dz)
    while dx != 0.0 and dz != 0.0 and unsupported(dx, dz):
        dx, dz = shrink(dx), shrink(dz)
    return dx, dz


def move(world: VoxelWorld, box: list[float], dx: float, dy: float, dz: float,
         step_height: float = 0.0, on_ground: bool = False, sneaking: bool = False) -> MoveResult:
    """Move ``box`` in place by up to (dx, dy, dz), as ``Entity.move`` does."""
    if sneaking and on_ground:
        dx, dz = _sneak_limit(world, box, dx, dz, step_height)
    want_x, want_y, want_z = dx, dy, dz
    reach = swept(box, dx, dy, dz)
    if step_height > 0.0 and (on_ground or dy < 0.0):
        # One query serves the move and a step-up attempt too: clipping looks only at boxes in
        # the way, so extra candidates change nothing.
        reach = (*reach[:4], max(reach[4], box[4] + step_height), reach[5])
    boxes = world.collision_boxes(*reach)
    dx, dy, dz, moved = _clip_xyz(boxes, box, dx, dy, dz)
    fall_dy = dy
    grounded = on_ground or (want_y != dy and want_y < 0.0)
    if step_height > 0.0 and grounded and (want_x != dx or want_z != dz):
        sx, sz, sy, drop, stepped = _try_step(boxes, box, want_x, want_z, step_height)
        if dx * dx + dz * dz < sx * sx + sz * sz:
            dx, dy, dz, moved, fall_dy = sx, sy, sz, stepped, drop
    box[:] = moved
    hit_y = want_y != fall_dy
    return MoveResult(dx, dy, dz, want_x != dx, hit_y, want_z != dz, hit_y and want_y < 0.0, fall_dy)
