"""The blocks the ``built`` town is made of (``clt_world/data/town_palette.yaml``): ground, walls, floors.

The agent's ``block_obs`` counts every block it sees as a sighting of that Malmo type's items,
so the visible scenery must not use any truth.xlsx type; the palette file says which blocks
it uses and tests pin the rule.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from clt_world import DataError
from clt_world.files import load_data
from clt_world.mission_terms import FLOOR_Y

PALETTE_FILE = "town_palette.yaml"


@dataclass(frozen=True)
class Scenery:
    type: str
    variant: str | None = None


@dataclass(frozen=True)
class Palette:
    layers: tuple[tuple[int, str], ...]  # FlatWorldGenerator layers, bottom to top: (count, block)
    biome: int
    wall: Scenery
    wall_height: int
    floors: Mapping[str, Scenery]        # location name -> its floor
    source: Path

    @property
    def ground(self) -> Scenery:
        """The top layer: the ground the agent walks on, at y = FLOOR_Y."""
        return Scenery(self.layers[-1][1])

    def generator_string(self) -> str:
        """A Minecraft 1.11 flat preset (version 3, block names) with an empty structure list,
        so no village is generated (an absent list would mean the default, ``village``)."""
        layers = ",".join(f"{n}*minecraft:{block}" if n > 1 else f"minecraft:{block}" for n, block in self.layers)
        return f"3;{layers};{self.biome};"

    def floor(self, location: str) -> Scenery:
        try:
            return self.floors[location]
        except KeyError:
            raise DataError(f"{self.source}: no floor for location {location!r}") from None

    def visible_blocks(self) -> tuple[Scenery, ...]:
        """Every scenery block at y >= FLOOR_Y, i.e. that the agent can see."""
        return (self.ground, self.wall, *self.floors.values())


@lru_cache(maxsize=1)
def load_palette() -> Palette:
    data, path = load_data(PALETTE_FILE, ("generator", "wall", "floors"))
    gen = data["generator"]
    if not isinstance(gen, dict) or not gen.get("layers"):
        raise DataError(f"{path}: generator needs layers")
    layers = []
    for i, layer in enumerate(gen["layers"]):
        if not (isinstance(layer, list) and len(layer) == 2 and isinstance(layer[0], int) and layer[0] > 0):
            raise DataError(f"{path}: generator.layers[{i}]: {layer!r} should be [count, block]")
        layers.append((layer[0], str(layer[1])))
    top = sum(n for n, _ in layers) - 1
    if top != FLOOR_Y:
        raise DataError(f"{path}: the generator's top layer is at y = {top}; the ground must be at y = {FLOOR_Y}")
    wall = data["wall"]
    height = wall.get("height") if isinstance(wall, dict) else None
    if not isinstance(height, int) or height < 2:
        raise DataError(f"{path}: wall.height should be a whole number >= 2 (a player jumps 1.25 blocks)")
    floors = data["floors"]
    if not isinstance(floors, dict):
        raise DataError(f"{path}: floors should map location names to blocks")
    return Palette(layers=tuple(layers), biome=int(gen.get("biome", 1)), wall=_scenery(wall, f"{path}: wall"),
                   wall_height=height, source=path,
                   floors=MappingProxyType({str(k): _scenery(v, f"{path}: floors.{k}") for k, v in floors.items()}))


def _scenery(entry: Any, where: str) -> Scenery:
    if not isinstance(entry, dict) or "type" not in entry:
        raise DataError(f"{where}: needs a block type")
    variant = entry.get("variant")
    return Scenery(str(entry["type"]), None if variant is None else str(variant))
