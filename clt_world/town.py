"""The town map: 18 labelled locations (``map.xlsx``) on the registered map complexities.

A map of complexity low, medium or high holds the locations of sets 0, 0-1 or 0-2 (6, 12 or
18 locations; :mod:`clt_world.maps`). The last row of map.xlsx (``loc == "map"``) is the whole extent of the town.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from clt_world.files import DataError, data_file, header_rows
from clt_world.maps import MAP_SETS
_COLUMNS = ("set", "loc", "xmin", "xmax", "zmin", "zmax", "xent", "zent", "xmid", "zmid")


class NotOnMap(ValueError):
    """A location name that is not one of the chosen map's locations."""


#: Side, in blocks, of the squares rectangles are filed under to find those near a point fast.
SQUARE = 8


def square_of(x: float, z: float) -> tuple[int, int]:
    return math.floor(x) // SQUARE, math.floor(z) // SQUARE


@dataclass(frozen=True)
class Rect:
    xmin: float
    xmax: float
    zmin: float
    zmax: float

    def contains(self, x: float, z: float, margin: float = 0.0) -> bool:
        return (self.xmin - margin <= x <= self.xmax + margin
                and self.zmin - margin <= z <= self.zmax + margin)

    def squares(self, margin: float = 0.0) -> Iterator[tuple[int, int]]:
        """The squares (see ``square_of``) that the rectangle grown by ``margin`` meets."""
        (x0, z0), (x1, z1) = square_of(self.xmin - margin, self.zmin - margin), \
            square_of(self.xmax + margin, self.zmax + margin)
        return ((bx, bz) for bx in range(x0, x1 + 1) for bz in range(z0, z1 + 1))


@dataclass(frozen=True)
class Location:
    """One labelled location: its rectangle, entrance and middle (world x, z)."""
    name: str
    set: int
    rect: Rect
    entrance: tuple[float, float]
    middle: tuple[float, float]

    def search_points(self, edge_offset: float = 5.0) -> tuple[tuple[str, tuple[float, float]], ...]:
        """The authors' search pattern: entrance, middle, then near the N, E, S and W edges."""
        r, (xm, zm) = self.rect, self.middle
        return (("entrance", self.entrance), ("middle", self.middle),
                ("north", (xm, r.zmin + edge_offset)), ("east", (r.xmax - edge_offset, zm)),
                ("south", (xm, r.zmax - edge_offset)), ("west", (r.xmin + edge_offset, zm)))


@dataclass(frozen=True)
class Town:
    all_locations: tuple[Location, ...]
    extent: Rect

    def locations(self, map_name: str) -> tuple[Location, ...]:
        """The locations of one map complexity, in map.xlsx order."""
        if map_name not in MAP_SETS:
            raise ValueError(f"map {map_name!r} is not one of {', '.join(MAP_SETS)}")
        top = MAP_SETS[map_name]
        return tuple(loc for loc in self.all_locations if loc.set <= top)

    def location(self, name: str) -> Location:
        for loc in self.all_locations:
            if loc.name == name:
                return loc
        raise KeyError(f"no location named {name!r}; known: {', '.join(l.name for l in self.all_locations)}")

    def location_on(self, map_name: str, name: str) -> Location:
        """The location called ``name`` on one map. A :class:`NotOnMap` error otherwise, saying
        which maps have it or which name was meant (spelling compared without case)."""
        on_map = self.locations(map_name)
        for loc in on_map:
            if loc.name == name:
                return loc
        listing = f"the {map_name} map's locations: {', '.join(l.name for l in on_map)}"
        folded = {" ".join(l.name.split()).casefold(): l for l in self.all_locations}
        meant = folded.get(" ".join(name.split()).casefold())
        if meant is None:
            close = difflib.get_close_matches(name.casefold(), list(folded), n=1, cutoff=0.6)
            close = close or [k for k in folded if name.strip() and name.strip().casefold() in k.split()]
            meant = folded[close[0]] if close else None
        if meant is not None and meant.name != name:
            where = "" if meant in on_map else f", which is not on the {map_name} map either"
            raise NotOnMap(f"{name!r} is not a location (did you mean {meant.name!r}{where}?); {listing}")
        if meant is not None:
            maps = " and ".join(m for m, top in MAP_SETS.items() if meant.set <= top)
            raise NotOnMap(f"{name!r} is not on the {map_name} map (only on {maps}); {listing}")
        raise NotOnMap(f"{name!r} is not a location; {listing}")

    def location_at(self, x: float, z: float, map_name: str | None, margin: float = 3.0) -> Location | None:
        """The location of ``map_name`` (None: of any map) whose rectangle, grown by ``margin``,
        holds (x, z); the last one in map.xlsx order wins where grown rectangles overlap (as the
        authors' loop did)."""
        found = None
        for loc in self._near(map_name, margin).get(square_of(x, z), ()):
            if loc.rect.contains(x, z, margin):
                found = loc
        return found

    def _near(self, map_name: str | None, margin: float) -> dict[tuple[int, int], list[Location]]:
        """Per square, the map's locations whose grown rectangle meets it, in map.xlsx order
        (worked out once per map and margin: the agent asks at every observation and hop)."""
        filed = self._filed.get((map_name, margin))
        if filed is None:
            filed = self._filed[(map_name, margin)] = {}
            for loc in self.all_locations if map_name is None else self.locations(map_name):
                for square in loc.rect.squares(margin):
                    filed.setdefault(square, []).append(loc)
        return filed

    @cached_property
    def _filed(self) -> dict[tuple[str | None, float], dict[tuple[int, int], list[Location]]]:
        return {}


def _number(row: dict, key: str, where: str) -> float:
    value = row[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DataError(f"{where}: column {key} holds {value!r}, not a number")
    return float(value)


def load_town(clt_dir: Path, verify: bool = True) -> Town:
    """Read map.xlsx (formula cells are read as their cached values)."""
    path = data_file(Path(clt_dir), "map.xlsx", verify)
    locations, extent = [], None
    for i, row in enumerate(header_rows(path, _COLUMNS)):
        name = row["loc"]
        if name is None:
            continue
        where = f"{path}: row {i + 2} ({name})"
        rect = Rect(*(_number(row, k, where) for k in ("xmin", "xmax", "zmin", "zmax")))
        if name == "map":
            extent = rect
            continue
        locations.append(Location(
            name=str(name), set=int(_number(row, "set", where)), rect=rect,
            entrance=(_number(row, "xent", where), _number(row, "zent", where)),
            middle=(_number(row, "xmid", where), _number(row, "zmid", where))))
    if extent is None:
        raise DataError(f"{path}: no 'map' row giving the town's extent")
    return Town(tuple(locations), extent)
