"""The authors' cached ConceptNet answers: ``conceptnet.xlsx``.

Per item: ``id_uri`` (the concept their ``get_uri`` chose for the Malmo type) and, for each
map set k (0 low, 1 medium, 2 high), ``setk_pLoc`` (the location labels, one per row, blank
below) and ``setk_lev0/1/2`` (Python list literals). The levels are *not* cumulative: in every
row the three lists are disjoint, lev1 naming only locations that lev0 lacks and lev2 only
those that neither lists, i.e. the locations first reached at 0, 1 and 2 RelatedTo hops. (So
also ``setk_levh`` = ``set2_levh`` restricted to map k's locations, for every row.)
"""

from __future__ import annotations

import ast
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from clt_world.files import DataError, data_file, header_rows
from clt_world.town import MAP_SETS
from harness.construal import Beliefs

HOPS = (0, 1, 2)
_COLUMNS = ("id_item", "id_block", "id_uri",
            *(f"set{k}_pLoc" for k in range(3)), *(f"set{k}_lev{h}" for k in range(3) for h in HOPS))


@dataclass(frozen=True)
class AuthorsTable:
    source: Path
    items: tuple[str, ...]
    concepts: dict[str, str]                                  # item -> id_uri
    locations: tuple[tuple[str, ...], ...]                    # per map set: setk_pLoc
    levels: dict[tuple[int, int], dict[str, tuple[str, ...]]]  # (map set, hop) -> item -> locations

    def concept(self, item: str) -> str:
        try:
            return self.concepts[item]
        except KeyError:
            raise DataError(f"{self.source}: no row for item {item!r}") from None


def _list_cell(value: object, where: str) -> tuple[str, ...]:
    try:
        parsed = ast.literal_eval(str(value)) if value not in (None, "") else []
    except (ValueError, SyntaxError):
        raise DataError(f"{where}: {value!r} is not a Python list literal") from None
    if not isinstance(parsed, list) or not all(isinstance(x, str) for x in parsed):
        raise DataError(f"{where}: {value!r} is not a list of location labels")
    return tuple(parsed)


@lru_cache(maxsize=4)
def _load(path: Path) -> AuthorsTable:
    rows = header_rows(path, _COLUMNS)
    items = tuple(str(r["id_item"]) for r in rows)
    concepts = {str(r["id_item"]): str(r["id_uri"]) for r in rows}
    locations = tuple(tuple(str(r[f"set{k}_pLoc"]) for r in rows if r[f"set{k}_pLoc"]) for k in range(3))
    levels: dict[tuple[int, int], dict[str, tuple[str, ...]]] = {}
    for k in range(3):
        for h in HOPS:
            col = f"set{k}_lev{h}"
            levels[k, h] = {str(r["id_item"]): _list_cell(r[col], f"{path}: row {n + 2} {col}")
                            for n, r in enumerate(rows)}
    return AuthorsTable(path, items, concepts, locations, levels)


def load_table(clt_dir: Path, verify: bool = True) -> AuthorsTable:
    """Read (once per process) conceptnet.xlsx from the authors' data directory."""
    return _load(data_file(Path(clt_dir), "conceptnet.xlsx", verify).resolve())


def location_order(table: AuthorsTable, map_name: str, locations: Sequence[str]) -> tuple[str, ...]:
    """The map's ``locations`` as ``setk_pLoc`` lists them: the order the authors' planner listed
    plans in, which decides how their seeded shuffle breaks ties."""
    k = MAP_SETS[map_name]
    if set(table.locations[k]) != set(locations) or len(table.locations[k]) != len(locations):
        raise DataError(f"{table.source}: set{k}_pLoc lists {sorted(table.locations[k])}, but the "
                        f"{map_name} map has {sorted(locations)}")
    return table.locations[k]


def authors_levels(table: AuthorsTable, items: Sequence[str], locations: Sequence[str],
                   map_name: str) -> dict[int, Beliefs]:
    """hop -> the locations first reached at that hop, over ``locations`` (the map's, in map order)."""
    k = MAP_SETS[map_name]
    location_order(table, map_name, locations)
    missing = [it for it in items if it not in table.concepts]
    if missing:
        raise DataError(f"{table.source}: no row for item(s) {', '.join(missing[:5])}")
    return {h: Beliefs.from_dict(items, locations, {it: table.levels[k, h][it] for it in items})
            for h in HOPS}
