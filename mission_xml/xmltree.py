"""Small helpers for writing Malmo's XML: its namespace, child elements, decimal text."""

from __future__ import annotations

from decimal import Decimal

from lxml import etree


from clt_world.mission_terms import MALMO_NS


def tag(name: str) -> str:
    """The qualified name of a Malmo element (every element of a mission is in its namespace)."""
    return f"{{{MALMO_NS}}}{name}"


def child(parent: etree._Element, name: str, text: str | None = None, /, **attrs: str | None) -> etree._Element:
    """Append element ``name`` with the given attributes (None ones left out), in that order."""
    el = etree.SubElement(parent, tag(name), {k: v for k, v in attrs.items() if v is not None})
    if text is not None:
        el.text = text
    return el


def decimal_text(value: float) -> str:
    """A number as xs:decimal text (no exponent), rounded to 6 places, without trailing zeros."""
    text = format(Decimal(repr(round(float(value), 6))), "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text
