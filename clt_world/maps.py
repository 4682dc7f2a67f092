"""The map complexities: one entry of the map registry each.

A map of complexity k holds the locations of map.xlsx sets 0..k, and truth.xlsx's ``s{k}_loc``
column says where the survey placed each item on it. The built-in three (low, medium, high: 6,
12 and 18 locations) are registered here; another map is one registration (in a plugin module)
beside its data: a set k in map.xlsx and an ``s{k}_loc`` column in truth.xlsx.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from clt_world.registry import Registry

#: The map complexities, registered below (and by plugins).
MAPS: Registry = Registry("map complexity", home="clt_world.maps")


@dataclass(frozen=True)
class MapComplexity:
    name: str
    set: int           # the highest map.xlsx location set on this map

    @property
    def label(self) -> str:
        return self.name.title()

    @property
    def survey_column(self) -> str:
        """truth.xlsx's column of where the survey placed each item on this map."""
        return f"s{self.set}_loc"


for _k, _name in enumerate(("low", "medium", "high")):
    MAPS.register(MapComplexity(_name, _k), builtin=True)


class MapSets(Mapping[str, int]):
    """map name -> its highest location set, over the registered maps (a live view)."""

    def __getitem__(self, name: str) -> int:
        if name not in MAPS:
            raise KeyError(name)
        return MAPS.get(name).set

    def __iter__(self) -> Iterator[str]:
        return iter(MAPS.names())

    def __len__(self) -> int:
        return len(MAPS)


MAP_SETS = MapSets()
