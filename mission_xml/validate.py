"""Validating mission XML against Malmo's own schema (``Mission.xsd`` under ``MALMO_XSD_PATH``).

Malmo itself refuses a mission its schema rejects, so every document we generate is checked
before it leaves the harness, and ``clt mission --validate FILE`` checks any file.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from lxml import etree

from clt_world.files import DataError
from clt_world.malmo_types import schema_dir as find_schema_dir
from mission_xml.xmltree import tag


class MissionInvalid(ValueError):
    """A mission document is not well-formed or not valid against Mission.xsd."""


@lru_cache(maxsize=4)
def _schema(mission_xsd: Path, _mtime: int) -> etree.XMLSchema:
    try:
        return etree.XMLSchema(etree.parse(str(mission_xsd)))
    except (OSError, etree.XMLSyntaxError, etree.XMLSchemaParseError) as exc:
        raise DataError(f"{mission_xsd}: not a readable Malmo schema ({exc}); point MALMO_XSD_PATH at Malmo's "
                        "Schemas folder") from None


def mission_schema_file(schema_dir: str | os.PathLike[str] | None = None) -> Path:
    """The ``Mission.xsd`` that judges missions (``MALMO_XSD_PATH``, see :func:`find_schema_dir`)."""
    return find_schema_dir(schema_dir) / "Mission.xsd"


def mission_schema(schema_dir: str | os.PathLike[str] | None = None) -> etree.XMLSchema:
    """Mission.xsd (which includes MissionHandlers.xsd and Types.xsd), parsed once."""
    path = mission_schema_file(schema_dir)
    return _schema(path, path.stat().st_mtime_ns)


def validate_mission(xml: str | bytes, schema_dir: str | os.PathLike[str] | None = None) -> None:
    """Raise :class:`MissionInvalid` quoting the parser's or the schema's message and line, and
    naming the schema file that judged."""
    data = xml.encode("utf-8") if isinstance(xml, str) else xml
    try:
        doc = etree.fromstring(data, etree.XMLParser(resolve_entities=False, no_network=True))
    except etree.XMLSyntaxError as exc:
        raise MissionInvalid(f"not well-formed XML: line {exc.lineno}: {exc.msg}") from None
    if doc.tag != tag("Mission"):
        raise MissionInvalid(f"line {doc.sourceline}: the root element is {doc.tag}, not {tag('Mission')}")
    path = mission_schema_file(schema_dir)
    schema = mission_schema(schema_dir)
    if not schema.validate(doc):
        errors = list(schema.error_log)
        first = errors[0]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise MissionInvalid(f"invalid against {path}: line {first.line}: {first.message}{more}")
