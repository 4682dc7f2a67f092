"""The item table: the 746 rows of the authors' ``truth.xlsx`` (Minecraft 1.11.2 items and recipes).

The display name (``id_item``) is the key everywhere. Several display names share one Malmo
type (the 16 colours of ``wool``, 42 kinds of ``spawn_egg``...), so the table keeps both and can
answer "which names could a sighting of type T be" (:meth:`ItemTable.names_of_type`), narrowed
by the colour or variant a dropped item reports when the name has one.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import Literal

from clt_world.files import DataError, data_file, header_rows, load_data
from clt_world.maps import MAPS

METHODS = ("craft", "smelt", "brew", "drop", "spawn", "gather", "empty")
VARIANTS_FILE = "item_variants.yaml"
_COLUMNS = ("type", "id_item", "id_block", "name", "method",
            "c0", "c1", "c2", "c3", "c4", "n0", "n1", "n2", "n3", "n4", "nC")   # and each map's survey column


@dataclass(frozen=True)
class Item:
    """One row of truth.xlsx."""
    index: int                      # row order (0-based), the authors' item index
    name: str                       # id_item: display name, unique
    malmo_type: str                 # id_block: the Malmo ItemType/BlockType name
    draw: Literal["item", "block"]  # DrawItem (ItemType rows) or DrawBlock (BlockType rows)
    survey: tuple[str, ...]         # survey location per map location set (low, medium, high: s0..s2_loc)
    method: str                     # how it is obtained: craft, smelt, brew, drop, spawn, gather, empty
    ingredients: tuple[tuple[str, int], ...]  # (ingredient display name, count)
    output_count: int               # nC: items one recipe makes
    colour: str | None = None       # Malmo Colour where the name implies one (orange wool -> ORANGE)
    variant: str | None = None      # Malmo Variation where the name implies one (spruce planks -> spruce)

    def survey_location(self, map_set: int) -> str:
        """Where the survey placed this item on the map with location sets 0..``map_set``."""
        return self.survey[map_set]


class ItemTable(Mapping[str, Item]):
    """Immutable mapping display name -> :class:`Item`, in truth.xlsx row order."""

    def __init__(self, items: list[Item], source: str = "<items>"):
        self._items = tuple(items)
        self._by_name = MappingProxyType({it.name: it for it in items})
        if len(self._by_name) != len(items):
            raise DataError(f"{source}: duplicate id_item names")
        self.source = source
        for it in items:
            for ing, _ in it.ingredients:
                if ing not in self._by_name:
                    raise DataError(f"{source}: {it.name!r} lists ingredient {ing!r}, which is not an item")

    def __getitem__(self, name: str) -> Item:
        return self._by_name[name]

    def __iter__(self) -> Iterator[str]:
        return (it.name for it in self._items)

    def __len__(self) -> int:
        return len(self._items)

    @property
    def items_in_order(self) -> tuple[Item, ...]:
        return self._items

    @cached_property
    def _by_type(self) -> Mapping[str, tuple[str, ...]]:
        groups: dict[str, list[str]] = {}
        for it in self._items:
            groups.setdefault(it.malmo_type, []).append(it.name)
        return MappingProxyType({k: tuple(v) for k, v in groups.items()})

    @property
    def malmo_types(self) -> tuple[str, ...]:
        return tuple(self._by_type)

    def names_of_type(self, malmo_type: str, colour: str | None = None,
                      variant: str | None = None) -> tuple[str, ...]:
        """Display names a sighting of ``malmo_type`` may be.

        Without colour or variant information every name of the type qualifies (as in the
        authors' code). With it, names that carry a different colour/variant are excluded.
        """
        names = self._by_type.get(malmo_type, ())
        if colour is not None:
            names = tuple(n for n in names if self[n].colour in (None, colour.upper()))
        if variant is not None:
            names = tuple(n for n in names if self[n].variant in (None, variant.lower()))
        return names


def _text(value: object) -> str | None:
    if value is None:
        return None
    s = str(value).strip()
    return None if s in ("", "None") else s


def _count(value: object, where: str) -> int:
    if value is None or value == "" or value == "None":
        return 0
    try:
        return int(value)
    except (TypeError, ValueError):
        raise DataError(f"{where}: {value!r} is not a count") from None


def load_variants() -> tuple[dict[str, str], dict[str, str], Path]:
    """The project's table of display-name colours and variants (``clt_world/data/item_variants.yaml``)."""
    data, path = load_data(VARIANTS_FILE, ("colour", "variant"))
    return dict(data["colour"] or {}), dict(data["variant"] or {}), path


def load_items(clt_dir: Path, verify: bool = True) -> ItemTable:
    """Read truth.xlsx from the authors' data directory."""
    path = data_file(Path(clt_dir), "truth.xlsx", verify)
    colours, variants, variants_path = load_variants()
    items = []
    surveyed = [m.survey_column for m in sorted(MAPS, key=lambda m: m.set)]
    for i, row in enumerate(header_rows(path, (*_COLUMNS, *surveyed))):
        where = f"{path}: row {i + 2}"
        name = _text(row["id_item"])
        if name is None:
            raise DataError(f"{where}: empty id_item")
        kind = _text(row["type"])
        if kind not in ("ItemType", "BlockType"):
            raise DataError(f"{where}: type {kind!r} is neither ItemType nor BlockType")
        method = _text(row["method"]) or "empty"
        if method not in METHODS:
            raise DataError(f"{where}: method {method!r} is not one of {', '.join(METHODS)}")
        ingredients = []
        for k in range(5):
            ing = _text(row[f"c{k}"])
            if ing is not None:
                ingredients.append((ing, _count(row[f"n{k}"], f"{where} n{k}")))
        survey = tuple(_text(row[column]) or "" for column in surveyed)
        items.append(Item(
            index=i, name=name, malmo_type=_text(row["id_block"]) or "",
            draw="item" if kind == "ItemType" else "block",
            survey=survey,
            method=method, ingredients=tuple(ingredients),
            output_count=_count(row["nC"], f"{where} nC"),
            colour=colours.get(name), variant=variants.get(name)))
    names = {it.name for it in items}
    unknown = sorted(n for n in (*colours, *variants) if n not in names)
    if unknown:
        raise DataError(f"{variants_path}: names not in truth.xlsx: {', '.join(unknown[:5])}")
    return ItemTable(items, source=str(path))
