"""The authors' item placement (``mission.placement: one_per_type``), draw for draw.

Their ``get_missionXML`` (chrismcclurg/CLT-Planning, models/malmo.py) seeds Python's global
generator with the trial seed, then draws one position per distinct Malmo type: first the
ItemType rows' types, then the BlockType rows' types, each list de-duplicated and sorted by
name, each type at the survey location of its first row. One position (their ``get_xz`` with
no noise, ``pRan = 0``) costs six draws: x and z inside the location's rectangle 3 blocks in
from its edges, a random location and an x and z inside it (unused), and the noise switch.
Block types on their problem list are skipped without a draw (except the first block type,
which their code always draws). Replaying the same calls on ``random.Random(seed)`` gives the
positions their code produced.

Types they drew that we do not (Malmo rejects them, or our hazard list adds them) still make
their draws here, so the positions of the others stay theirs.
"""

from __future__ import annotations

import random

from harness.world import MAP_SETS, Item, Location, Rect, World
from harness.world.malmo_types import rejected_types
from mission_xml.datafiles import whole_number
from mission_xml.geometry import INTERIOR_MARGIN
from mission_xml.skips import hazard_types

#: (first truth.xlsx row of the type, its survey location, x, z) of one authors' draw.
ColumnDraw = tuple[Item, str, int, int]


def authors_draws(world: World, map_name: str, seed: int) -> list[ColumnDraw]:
    """The drawn types' positions in the authors' order (types we do not draw left out)."""
    rng = random.Random(seed)  # the same stream as their random.seed(seed)
    map_set = MAP_SETS[map_name]
    locations = world.town.locations(map_name)
    rects = {loc.name: loc.rect for loc in locations}
    their_problems = hazard_types(authors_only=True)
    rejected = {(r.malmo_type, world.items[r.name].draw) for r in rejected_types(world.items)}
    not_drawn = hazard_types()
    out: list[ColumnDraw] = []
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
            if malmo_type in not_drawn or (malmo_type, kind) in rejected:
                continue
            out.append((first, location, x, z))
    return out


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
