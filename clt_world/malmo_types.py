"""The item and block types Malmo 0.37 accepts, read from its own schema (``Types.xsd``).

Malmo's convention is the environment variable ``MALMO_XSD_PATH`` pointing at its
``Schemas`` folder. The ``ItemType`` and ``BlockType`` enumerations there are the authority
(the ``MinecraftItems.txt``/``MinecraftBlocks.txt`` lists beside them are older and lack 1.9+
types such as ``dark_oak_boat``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from clt_world.files import DataError
from clt_world.items import ItemTable
from clt_world.paths import beside_checkout

_XS = "{http://www.w3.org/2001/XMLSchema}"
#: A source checkout's fallback: Malmo's schemas in ``../shared`` (None when installed).
_DEFAULT_SCHEMAS = beside_checkout("malmo", "Schemas")


class SchemaPathError(DataError):
    """``MALMO_XSD_PATH`` (or an explicit schema folder) is set but holds no Malmo schemas."""


def schema_dir(explicit: str | os.PathLike[str] | None = None) -> Path:
    """Malmo's Schemas folder: ``explicit``, else ``MALMO_XSD_PATH``, else (in a source checkout)
    ``../shared/malmo/Schemas``.

    A folder the caller or the user named is used or refused, never passed over for the default.
    """
    env = os.environ.get("MALMO_XSD_PATH")
    if explicit is not None or env:
        named = Path(explicit if explicit is not None else env)
        what = f"schema folder {str(named)!r}" if explicit is not None else f"MALMO_XSD_PATH={str(named)!r}"
        if not (named / "Mission.xsd").is_file():
            raise SchemaPathError(f"{what}: no Mission.xsd there; point it at Malmo's Schemas folder "
                                  "(e.g. Malmo/Schemas)" + (f", or unset it to use {_DEFAULT_SCHEMAS}"
                                                            if _DEFAULT_SCHEMAS is not None else ""))
        return named.resolve()
    if _DEFAULT_SCHEMAS is None:
        raise DataError("Malmo's schemas (Mission.xsd): set MALMO_XSD_PATH to Malmo's Schemas folder")
    if (_DEFAULT_SCHEMAS / "Mission.xsd").is_file():
        return _DEFAULT_SCHEMAS.resolve()
    raise DataError(f"Malmo's schemas (Mission.xsd) not found in {_DEFAULT_SCHEMAS}; set MALMO_XSD_PATH to "
                    "Malmo's Schemas folder")


@lru_cache(maxsize=8)
def _enumerations(types_xsd: Path) -> dict[str, tuple[str, ...]]:
    from lxml import etree

    try:
        tree = etree.parse(str(types_xsd))
    except (OSError, etree.XMLSyntaxError) as exc:
        raise DataError(f"{types_xsd}: not a readable Malmo schema ({exc}); point MALMO_XSD_PATH at Malmo's "
                        "Schemas folder") from None
    out = {}
    for st in tree.iter(f"{_XS}simpleType"):
        values = [e.get("value") for e in st.iter(f"{_XS}enumeration")]
        if values:
            out[st.get("name")] = tuple(values)
    return out


def enumeration(name: str, directory: Path | None = None) -> tuple[str, ...]:
    """One ``xs:simpleType`` enumeration of Types.xsd (``ItemType``, ``BlockType``, ``Colour``...)."""
    values = _enumerations(schema_dir(directory) / "Types.xsd").get(name)
    if values is None:
        raise DataError(f"{schema_dir(directory) / 'Types.xsd'}: no enumeration named {name}")
    return values


@dataclass(frozen=True)
class Rejected:
    name: str
    malmo_type: str
    reason: str


def rejected_types(items: ItemTable, directory: Path | None = None) -> list[Rejected]:
    """Items whose Malmo type the schema would refuse in the draw element the table asks for.

    ``DrawBlock`` takes a ``BlockType``; ``DrawItem`` takes ``BlockOrItem`` (either enumeration).
    """
    blocks = set(enumeration("BlockType", directory))
    either = blocks | set(enumeration("ItemType", directory))
    out = []
    for it in items.items_in_order:
        if it.draw == "block" and it.malmo_type not in blocks:
            out.append(Rejected(it.name, it.malmo_type, "not a BlockType (DrawBlock)"))
        elif it.draw == "item" and it.malmo_type not in either:
            out.append(Rejected(it.name, it.malmo_type, "neither ItemType nor BlockType (DrawItem)"))
    return out
