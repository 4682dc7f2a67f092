"""From observations to sightings: which items the agent has seen, and at which location.

Dropped items in the ``item_obs`` range and blocks in the ``block_obs`` grid both count, whether
the agent was looking for them or not. A sighting's location is the map location whose rectangle,
grown by 3 blocks, the agent stands in (the authors' rule); sightings elsewhere are not located
and not kept. One Malmo type can stand for several display names (16 colours of ``wool``...):
a sighting counts for every name it may be, narrowed by the colour or variation a dropped item
reports.
"""

from __future__ import annotations

from collections import defaultdict

from harness.malmo.observation import Observation
from harness.world.items import ItemTable
from harness.world.town import Town


class SightingLog:
    def __init__(self, items: ItemTable, town: Town, map_name: str, range_name: str = "item_obs",
                 grid_name: str = "block_obs", margin: float = 3.0):
        self.items, self.town, self.map_name = items, town, map_name
        self.range_name, self.grid_name, self.margin = range_name, grid_name, margin
        self.seen: dict[str, set[str]] = defaultdict(set)   # display name -> locations
        self._type_names: dict[tuple[str, str | None, str | None], tuple[str, ...]] = {}

    def _names(self, malmo_type: str, colour: str | None = None, variation: str | None = None) -> tuple[str, ...]:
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
        for block in set(obs.grids.get(self.grid_name, ())):
            if block:
                names.update(self._names(block))
        return names

    def __call__(self, obs: Observation) -> None:
        if not obs.has_position:
            return
        loc = self.town.location_at(obs.x, obs.z, self.map_name, self.margin)  # type: ignore[arg-type]
        if loc is None:
            return
        for name in self.names_in(obs):
            self.seen[name].add(loc.name)

    def has_seen(self, item: str, location: str | None = None) -> bool:
        locs = self.seen.get(item, ())
        return bool(locs) if location is None else location in locs

    def pairs(self) -> tuple[tuple[str, str], ...]:
        """Every (item, location) sighting so far, sorted."""
        return tuple(sorted((item, loc) for item, locs in self.seen.items() for loc in locs))
