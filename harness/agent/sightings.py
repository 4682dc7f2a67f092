"""From observations to sightings: which items the agent has seen, and at which location.

Dropped items in the ``item_obs`` range and blocks in the ``block_obs`` grid both count, whether
the agent was looking for them or not. A sighting's location is found by one of two lookups:

- ``map``: the location of the trial's map whose rectangle, grown by 3 blocks, holds the agent's
  position (the last in map.xlsx order where grown rectangles overlap);
- ``authors`` (their ``get_loc``): the position rounded to whole blocks, as their observation loop
  rounded it, tried against all 18 locations of map.xlsx, whatever the map; the last match wins.
  A sighting on the ground of a location that is not on the map, or where its margin overlaps
  that of a map location listed before it, goes to that location. Such sightings are kept (they
  count as observations, as the authors' did); beliefs drop them, as their ``revise`` did.

Sightings outside every grown rectangle are not located and not kept. The same lookup says
which location the agent is inside, for searches.

One Malmo type can stand for several display names (16 colours of ``wool``...): a sighting
counts for every name it may be, narrowed by the colour or variation a dropped item reports
(``identification="narrowed"``), or by its type alone (``"type"``, the authors' ``process()``: one
seen type counts for every row of that type, so it also satisfies a search for any of them).

The log numbers the observations it is given and remembers when each (name, location) was first
seen and when the agent was inside each location, so a search can tell whether an item was
missed on arrival (the authors recorded a failed search at every such observation).
"""

from __future__ import annotations

from bisect import bisect_left
from collections import defaultdict
from collections.abc import Sequence

from clt_world.items import ItemTable
from clt_world.mission_terms import BLOCK_OBS, ITEM_OBS
from clt_world.town import Location, Town
from harness.malmo.observation import Observation


IDENTIFICATIONS = ("narrowed", "type")
LOOKUPS = ("map", "authors")


class SightingLog:
    def __init__(self, items: ItemTable, town: Town, map_name: str, range_name: str = ITEM_OBS,
                 grid_name: str = BLOCK_OBS, margin: float = 3.0, identification: str = "narrowed",
                 lookup: str = "map"):
        if identification not in IDENTIFICATIONS:
            raise ValueError(f"identification {identification!r} is not one of {', '.join(IDENTIFICATIONS)}")
        if lookup not in LOOKUPS:
            raise ValueError(f"location lookup {lookup!r} is not one of {', '.join(LOOKUPS)}")
        self.items, self.town, self.map_name = items, town, map_name
        self.range_name, self.grid_name, self.margin = range_name, grid_name, margin
        self.by_type_only = identification == "type"
        self.authors_lookup = lookup == "authors"
        self.seen: dict[str, set[str]] = defaultdict(set)   # display name -> locations
        self.observations = 0                                # observations given so far
        self.first_seen: dict[tuple[str, str], int] = {}     # (name, location) -> observation number
        self._inside: dict[str, list[int]] = defaultdict(list)   # location -> observation numbers there
        self._type_names: dict[tuple[str, str | None, str | None], tuple[str, ...]] = {}
        #: bumped at every new (name, location) sighting: what was found can only change then
        self.version = 0
        self._last_grid: Sequence[str] = ()           # the last grid, and the names its blocks may be
        self._last_grid_names: frozenset[str] = frozenset()

    def _names(self, malmo_type: str, colour: str | None = None, variation: str | None = None) -> tuple[str, ...]:
        if self.by_type_only:
            colour = variation = None
        key = (malmo_type, colour, variation)
        names = self._type_names.get(key)
        if names is None:
            names = self._type_names[key] = self.items.names_of_type(malmo_type, colour, variation)
        return names

    def names_in(self, obs: Observation) -> set[str]:
        """Display names an observation shows (before locating them)."""
        names: set[str] = set()
        for e in obs.items_in(self.range_name):
            names.update(self._names(e.name, e.colour, e.variation))
        names.update(self._names_on(obs.grids.get(self.grid_name, ())))
        return names

    def _names_on(self, grid: Sequence[str]) -> frozenset[str]:
        """The names a grid's blocks may be. The last grid's are kept: a walker sees the same
        grid for several ticks running."""
        if grid is not self._last_grid and grid != self._last_grid:
            names: set[str] = set()
            for block in set(grid):
                if block:
                    names.update(self._names(block))
            self._last_grid, self._last_grid_names = grid, frozenset(names)
        return self._last_grid_names

    def location_of(self, x: float, z: float) -> Location | None:
        """The location a sighting made at (x, z) is filed under (see the module docstring)."""
        if self.authors_lookup:
            return self.town.location_at(round(x), round(z), None, self.margin)   # half to even, as numpy
        return self.town.location_at(x, z, self.map_name, self.margin)

    def __call__(self, obs: Observation) -> None:
        n = self.observations = self.observations + 1
        if not obs.has_position:
            return
        loc = self.location_of(obs.x, obs.z)  # type: ignore[arg-type]
        if loc is None:
            return
        self._inside[loc.name].append(n)
        for name in self.names_in(obs):
            if loc.name not in self.seen[name]:
                self.seen[name].add(loc.name)
                self.first_seen[(name, loc.name)] = n
                self.version += 1

    def first_inside(self, location: str, since: int) -> int | None:
        """The number of the first observation made inside ``location`` after observation ``since``."""
        visits = self._inside.get(location, [])
        k = bisect_left(visits, since + 1)
        return visits[k] if k < len(visits) else None

    def missed_on_arrival(self, item: str, location: str, since: int) -> bool:
        """Whether, after observation ``since``, the agent observed inside ``location`` before it
        first saw ``item`` there (or never saw it there)."""
        inside = self.first_inside(location, since)
        if inside is None:
            return False
        first = self.first_seen.get((item, location))
        return first is None or first > inside

    def has_seen(self, item: str, location: str | None = None) -> bool:
        locs = self.seen.get(item, ())
        return bool(locs) if location is None else location in locs

    def pairs(self) -> tuple[tuple[str, str], ...]:
        """Every (item, location) sighting so far, sorted."""
        return tuple(sorted((item, loc) for item, locs in self.seen.items() for loc in locs))
