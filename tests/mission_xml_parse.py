"""Reading generated missions back in tests: what the XML itself says, not what the builder meant."""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from mission_xml.xmltree import MALMO_NS

NS = {"m": MALMO_NS}


@dataclass(frozen=True)
class Drawn:
    tag: str          # DrawItem or DrawBlock
    type: str
    x: int
    y: int
    z: int
    colour: str | None
    variant: str | None


def parse(xml: str | bytes) -> etree._Element:
    return etree.fromstring(xml.encode("utf-8") if isinstance(xml, str) else xml)


def find(root: etree._Element, path: str) -> etree._Element:
    el = root.find(path, NS)
    assert el is not None, f"no {path} in the mission"
    return el


def drawn_items(root: etree._Element) -> list[Drawn]:
    """The DrawItem and DrawBlock elements of the DrawingDecorator, in document order."""
    out = []
    for el in find(root, ".//m:DrawingDecorator"):
        name = etree.QName(el).localname
        if name in ("DrawItem", "DrawBlock"):
            out.append(Drawn(name, el.get("type"), int(el.get("x")), int(el.get("y")), int(el.get("z")),
                             el.get("colour"), el.get("variant")))
    return out


def cuboids(root: etree._Element) -> list[dict[str, str]]:
    return [dict(el.attrib) for el in root.iterfind(".//m:DrawingDecorator/m:DrawCuboid", NS)]
