"""The authors' terrain edits on their saved town (``clt_world/data/authors_terrain.yaml``), drawn with
``mission.terrain: authors`` (the default in ``mission.world: file`` missions, on top of the
user's copy of that map; ``configs/paper.yaml`` draws them over the built town too), first in the
DrawingDecorator, before the items, where their document drew them.

The edits use blocks that are also items of truth.xlsx (glowstone over the landfill, dirt and
flowers in the farm and garden, a blue shulker box floor in the lake, fences, iron bars, glass
panes, planks floors...), so the agent sees them in ``block_obs`` and, identifying by type,
counts them as sightings, as the authors' agent did; the ``built`` town's own scenery keeps out of
the item types. Each edit is one ``DrawCuboid`` (they wrote a ``DrawBlock`` per block: the same
blocks, and since nothing is drawn before them, no item for a cuboid to clear)."""

from __future__ import annotations

from functools import lru_cache

from clt_world import DataError, World
from clt_world.files import load_data
from mission_xml.drawing import Cuboid

TERRAIN_FILE = "authors_terrain.yaml"


@lru_cache(maxsize=1)
def _edits() -> tuple[tuple[Cuboid, str | None], ...]:
    """(cuboid, location it needs on the map or None), in the authors' order."""
    data, path = load_data(TERRAIN_FILE, ("edits",))
    out = []
    for i, entry in enumerate(data["edits"] or ()):
        ok = isinstance(entry, list) and len(entry) in (7, 8) and all(
            isinstance(v, int) and not isinstance(v, bool) for v in entry[1:7])
        if not ok:
            raise DataError(f"{path}: edits[{i}]: {entry!r} should be [block, xmin, xmax, ymin, ymax, zmin, zmax"
                            f"(, location)]")
        block, xmin, xmax, ymin, ymax, zmin, zmax = entry[:7]
        if xmin > xmax or ymin > ymax or zmin > zmax:
            raise DataError(f"{path}: edits[{i}]: a lower bound exceeds its upper bound")
        out.append((Cuboid(str(block), xmin, ymin, zmin, xmax, ymax, zmax), entry[7] if len(entry) == 8 else None))
    return tuple(out)


def authors_terrain(world: World, map_name: str) -> tuple[Cuboid, ...]:
    """The edits for one map: the location-bound ones only when the location is on it."""
    on_map = {loc.name for loc in world.town.locations(map_name)}
    return tuple(c for c, needs in _edits() if needs is None or needs in on_map)
