"""The authors' item placement, draw for draw: ``mission.placement: authors_exact`` as their code
wrote it, and ``one_per_type`` (their positions, settled so that everything can be seen).

Their ``get_missionXML`` (chrismcclurg/CLT-Planning, models/malmo.py) seeds Python's global
generator with the trial seed, then draws one position per distinct Malmo type: first the
ItemType rows' types, then the BlockType rows' types, each list de-duplicated and sorted by
name, each type at the survey location of its first row. One position (their ``get_xz`` with
no noise, ``pRan = 0``) costs six draws: x and z inside the location's rectangle 3 blocks in
from its edges, a random location and an x and z inside it (unused), and the noise switch.
Block types on their problem list are skipped without a draw (except the first block type,
which their code always draws). Replaying the same calls on ``random.Random(seed)`` gives the
positions their code produced. Their y is 4 for the first item and the first block, 5 for all
the others (the way they built the string), whatever else the column holds: in Malmo an item
drawn where a later block goes ends inside it and is pushed out, usually onto the block's top.

Types Malmo's schema rejects (``end_crystal``) still make their draws, so the positions of the
others stay theirs; no mission can hold them (Malmo would refuse the whole mission), so the
draw is reported and left out.
"""

from __future__ import annotations

import random
from functools import lru_cache
from typing import NamedTuple

from clt_world import MAP_SETS, Item, Location, Rect, World
from clt_world.malmo_types import rejected_types
from mission_xml.datafiles import whole_number
from mission_xml.geometry import INTERIOR_MARGIN
from mission_xml.skips import hazard_types

#: (first truth.xlsx row of the type, its survey location, x, z) of one authors' draw.
ColumnDraw = tuple[Item, str, int, int]

#: The heights their code wrote: the first DrawItem and the first DrawBlock, and all the others.
FIRST_Y, OTHER_Y = 4, 5


class AuthorsDraw(NamedTuple):
    """One DrawItem or DrawBlock of their document."""
    first: Item          # the first truth.xlsx row of the type (its display name, its Malmo type)
    location: str        # that row's survey location on the map
    x: int
    y: int
    z: int
    rejected: bool       # Malmo's schema refuses the type in this element


@lru_cache(maxsize=64)
def their_draws(world: World, map_name: str, seed: int) -> tuple[AuthorsDraw, ...]:
    """Every DrawItem, then every DrawBlock, their code wrote for a trial seed, in their order."""
    rng = random.Random(seed)  # the same stream as their random.seed(seed)
    map_set = MAP_SETS[map_name]
    locations = world.town.locations(map_name)
    rects = {loc.name: loc.rect for loc in locations}
    their_problems = hazard_types(authors_only=True)
    rejected = {(r.malmo_type, world.items[r.name].draw) for r in rejected_types(world.items)}
    out: list[AuthorsDraw] = []
    for kind in ("item", "block"):
        first_rows: dict[str, Item] = {}
        for it in world.items.items_in_order:
            if it.draw == kind:
                first_rows.setdefault(it.malmo_type, it)
        for n, malmo_type in enumerate(sorted(first_rows)):
            if kind == "block" and n > 0 and malmo_type in their_problems:
                continue
            first = first_rows[malmo_type]
            location = first.survey_location(map_set)
            x, z = _their_position(rng, rects[location], locations)
            out.append(AuthorsDraw(first, location, x, FIRST_Y if n == 0 else OTHER_Y, z,
                                   (malmo_type, kind) in rejected))
    return tuple(out)


def authors_draws(world: World, map_name: str, seed: int) -> list[ColumnDraw]:
    """The drawn types' positions in the authors' order, without the types we do not draw
    (rejected by Malmo, or on our hazard list): ``one_per_type``."""
    not_drawn = hazard_types()
    return [(d.first, d.location, d.x, d.z) for d in their_draws(world, map_name, seed)
            if not d.rejected and d.first.malmo_type not in not_drawn]


def _their_position(rng: random.Random, rect: Rect, locations: tuple[Location, ...]) -> tuple[int, int]:
    """Their get_xz with pRan = 0: six draws, the position inside ``rect``."""
    x = rng.randint(*_inner(rect.xmin, rect.xmax))
    z = rng.randint(*_inner(rect.zmin, rect.zmax))
    other = locations[rng.randint(0, len(locations) - 1)].rect
    rng.randint(*_inner(other.xmin, other.xmax))
    rng.randint(*_inner(other.zmin, other.zmax))
    rng.choice((0, 0, 0))  # their noise switch: with pRan = 0 it never picks the random location
    return x, z


def _inner(lo: float, hi: float) -> tuple[int, int]:
    return (whole_number(lo, "map.xlsx") + INTERIOR_MARGIN, whole_number(hi, "map.xlsx") - INTERIOR_MARGIN)
