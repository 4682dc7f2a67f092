"""What a DrawingDecorator holds: cuboids of scenery and the placed items, as XML elements."""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from mission_xml.placement import Placed
from mission_xml.xmltree import child


@dataclass(frozen=True)
class Cuboid:
    """A filled box of one block type, bounds inclusive (Malmo's ``DrawCuboid``)."""
    type: str
    x1: int
    y1: int
    z1: int
    x2: int
    y2: int
    z2: int
    variant: str | None = None

    @property
    def volume(self) -> int:
        return (self.x2 - self.x1 + 1) * (self.y2 - self.y1 + 1) * (self.z2 - self.z1 + 1)


def draw_cuboid(parent: etree._Element, c: Cuboid) -> etree._Element:
    return child(parent, "DrawCuboid", x1=str(c.x1), y1=str(c.y1), z1=str(c.z1),
                 x2=str(c.x2), y2=str(c.y2), z2=str(c.z2), type=c.type, variant=c.variant)


def draw_placed(parent: etree._Element, p: Placed) -> etree._Element:
    """``DrawItem`` for an item type, ``DrawBlock`` for a block type."""
    return child(parent, "DrawItem" if p.draw == "item" else "DrawBlock",
                 x=str(p.x), y=str(p.y), z=str(p.z), type=p.malmo_type, variant=p.variant, colour=p.colour)
