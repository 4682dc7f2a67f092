"""Where each item of truth.xlsx lies in a mission: a pure function of (map, seed, mode).

``every_item`` (the default): every item a mission can draw (see :mod:`mission_xml.skips`) is
drawn once, at its survey location for the map, in a block column inside the location's
rectangle 3 blocks in from its edges. The columns come from a shuffle of the location's interior
with ``random.Random`` keyed by (map, seed), so every plan run of a trial sees the same world.
Locations are crowded (the low map's house gets 154 blocks and 273 items for 108 interior
columns), so the blocks are laid out to keep the location walkable and everything visible:
- a block that is a full solid cube (:mod:`clt_world.blocks`) is set into the floor
  (y = 3, one per column): ``block_obs`` reaches one block below the agent's feet, so it is seen,
  and the agent walks over it;
- the other blocks (flowers, fences, slabs, chests...) and full cubes beyond one per column stand
  on the ground (y = 4) in columns of their own, stacked one high (y = 5: still inside
  ``block_obs``) only when the location has no room left, so that items keep ground;
- items lie on the ground (y = 4, where ``item_obs`` sees them from the ground) in columns
  without a standing block, one per column while there is room, then several to a column;
- the columns of the location's search points (middle, north, east, south, west) are the last a
  standing block takes, so the agent can stand where its search leads it;
- colour and variant come from the display name (``orange stained glass`` is drawn orange).

``authors_exact``: the DrawItems and DrawBlocks exactly as the authors' code wrote them
(:mod:`mission_xml.authors_placement`): one per distinct Malmo type, in their order (items, then
blocks), at their x and z, at y = 4 for the first item and the first block and y = 5 for all the
others, with nothing moved or stacked and no colour or variant (they drew the defaults). Types on
our hazard list that theirs lacked are drawn as they drew them; a type Malmo's schema refuses
cannot be (Malmo would refuse the mission) and is left out with a WARNING. In Malmo, and in the
mock, many of these items end inside a later block and are pushed out of it, mostly onto its top,
out of ``item_obs`` from the ground; blocks at y = 5 float at head height.

``one_per_type``: the authors' scheme settled to be seen: one draw per
distinct Malmo type, at the first row's survey location, at their (x, z). Their y was 4 for the
very first item and block and 5 for all others (an artefact of how they built the string): here
heights follow the same rule as above (a full cube in the floor, other blocks on the ground, a
later block in the same column stacked on top where their later block overwrote the earlier one,
items on top of a column's standing block). Where their positions put more in one column than
can be seen from the ground (a third standing block, an item on a block a block high), that draw
moves to the nearest interior column where it can be seen: a few per mission, so nothing drawn
is lost or hidden. Each draw carries the display name, colour and variant of the type's first
row (the authors drew the default).
"""

from __future__ import annotations

import logging
import math
import random
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

from clt_world import MAP_SETS, DataError, Item, Location, World
from clt_world.blocks import collision_top, is_full_cube
from clt_world.mission_terms import FLOOR_Y, GROUND_Y
from mission_xml.authors_placement import ColumnDraw, authors_draws, their_draws
from mission_xml.datafiles import whole_number
from mission_xml.geometry import INTERIOR_MARGIN, TOP_VISIBLE_Y
from mission_xml.skips import skipped_items

PlacementMode = Literal["every_item", "one_per_type", "authors_exact"]
PLACEMENT_MODES: tuple[str, ...] = ("every_item", "one_per_type", "authors_exact")

Column = tuple[int, int]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Placed:
    """One item as the mission draws it (``DrawItem`` for draw == "item", else ``DrawBlock``)."""
    name: str                        # truth.xlsx display name
    malmo_type: str
    draw: Literal["item", "block"]
    x: int
    y: int
    z: int
    location: str                    # the survey location it was placed in
    colour: str | None = None
    variant: str | None = None


@lru_cache(maxsize=64)
def item_placements(world: World, map_name: str, seed: int,
                    mode: PlacementMode = "every_item") -> tuple[Placed, ...]:
    """Every drawn item's position: ``every_item`` in truth.xlsx order, ``one_per_type`` and
    ``authors_exact`` in the authors' draw order."""
    if map_name not in MAP_SETS:
        raise ValueError(f"map {map_name!r} is not one of {', '.join(MAP_SETS)}")
    if mode == "authors_exact":
        return _exact(world, map_name, seed)
    if mode == "every_item":
        draws = _every_item(world, map_name, seed)
    elif mode == "one_per_type":
        draws = authors_draws(world, map_name, seed)
    else:
        raise ValueError(f"placement {mode!r} is not one of {', '.join(PLACEMENT_MODES)}")
    return settle(draws, {loc.name: interior_columns(loc) for loc in world.town.locations(map_name)})


def settle(draws: Sequence[ColumnDraw], interiors: dict[str, list[Column]]) -> tuple[Placed, ...]:
    """Give each draw its y, so that everything drawn can be seen from the ground: the first full
    cube of a column is set into the floor; other blocks stand on the ground, at most
    ``TOP_VISIBLE_Y - GROUND_Y + 1`` high; items lie on top of their column's standing block,
    where it is lower than one block. A draw that would not be seen where its column says (the
    authors' positions can put several in one column) moves to the nearest interior column of
    its location where it can be."""
    layers = TOP_VISIBLE_Y - GROUND_Y + 1
    floor_taken: set[Column] = set()
    standing: dict[Column, list[str]] = {}
    at: dict[int, tuple[int, int, int]] = {}          # draw index -> (x, y, z)

    def nearest(location: str, x: int, z: int, fits) -> Column:
        spots = [c for c in interiors[location] if fits(c)]
        if not spots:
            raise DataError(f"{location}: no interior column left where its items can be seen")
        return min(spots, key=lambda c: ((c[0] - x) ** 2 + (c[1] - z) ** 2, c[1], c[0]))

    for n, (item, location, x, z) in enumerate(draws):
        if item.draw != "block":
            continue
        if is_full_cube(item.malmo_type) and (x, z) not in floor_taken:
            floor_taken.add((x, z))
            at[n] = (x, FLOOR_Y, z)
            continue
        if len(standing.get((x, z), ())) >= layers:
            x, z = nearest(location, x, z, lambda c: len(standing.get(c, ())) < layers)
        standing.setdefault((x, z), []).append(item.malmo_type)
        at[n] = (x, GROUND_Y + len(standing[(x, z)]) - 1, z)

    def item_visible(c: Column) -> bool:
        under = standing.get(c, ())
        return not under or (len(under) == 1 and collision_top(under[0]) < 1)

    out = []
    for n, (item, location, x, z) in enumerate(draws):
        if item.draw == "block":
            x, y, z = at[n]
        else:
            if not item_visible((x, z)):
                x, z = nearest(location, x, z, item_visible)
            y = GROUND_Y + len(standing.get((x, z), ()))
        out.append(Placed(item.name, item.malmo_type, item.draw, x, y, z, location, item.colour, item.variant))
    return tuple(out)


def _exact(world: World, map_name: str, seed: int) -> tuple[Placed, ...]:
    out = []
    for d in their_draws(world, map_name, seed):
        if d.rejected:
            if d.first.malmo_type not in _SAID:      # once per type and process: every mission has it
                _SAID.add(d.first.malmo_type)
                log.warning("authors_exact: their %s of %s (%s) is left out of every mission: Malmo's schema "
                            "refuses the type, and would refuse the whole mission (clt mission --census lists "
                            "where they drew it)", _ELEMENT[d.first.draw], d.first.malmo_type, d.first.name)
            continue
        out.append(Placed(d.first.name, d.first.malmo_type, d.first.draw, d.x, d.y, d.z, d.location))
    return tuple(out)


_ELEMENT = {"item": "DrawItem", "block": "DrawBlock"}
_SAID: set[str] = set()


def interior_columns(location: Location) -> list[Column]:
    """The block columns 3 in from the rectangle's edges (bounds inclusive), row by row."""
    r = location.rect
    where = f"map.xlsx ({location.name})"
    x0, x1 = whole_number(r.xmin, where) + INTERIOR_MARGIN, whole_number(r.xmax, where) - INTERIOR_MARGIN
    z0, z1 = whole_number(r.zmin, where) + INTERIOR_MARGIN, whole_number(r.zmax, where) - INTERIOR_MARGIN
    return [(x, z) for z in range(z0, z1 + 1) for x in range(x0, x1 + 1)]


def _every_item(world: World, map_name: str, seed: int) -> list[ColumnDraw]:
    rng = random.Random(f"every_item:{map_name}:{seed}")
    map_set = MAP_SETS[map_name]
    skipped = {s.name for s in skipped_items(world.items)}
    at: dict[str, list[Item]] = {}
    for it in world.items.items_in_order:
        if it.name not in skipped:
            at.setdefault(it.survey_location(map_set), []).append(it)
    draws: list[ColumnDraw] = []
    for location in world.town.locations(map_name):  # map.xlsx order: one stream for the map
        draws += _spread(rng, location, at.get(location.name, []))
    return sorted(draws, key=lambda d: d[0].index)


def _spread(rng: random.Random, location: Location, items: list[Item]) -> list[ColumnDraw]:
    """Columns for one location's items: full cubes in the floor, then the other blocks standing
    in columns of their own, then items: in empty columns first, then on low blocks."""
    columns = interior_columns(location)
    stand = {(math.floor(x), math.floor(z)) for _, (x, z) in location.search_points()}
    open_ground = [c for c in columns if c not in stand]
    search_points = [c for c in columns if c in stand]
    rng.shuffle(open_ground)
    rng.shuffle(search_points)
    order = open_ground + search_points
    floor_spots = list(columns)
    rng.shuffle(floor_spots)
    blocks = [it for it in items if it.draw == "block"]
    in_floor = [it for it in blocks if is_full_cube(it.malmo_type)][:len(floor_spots)]
    standing = [it for it in blocks if it not in in_floor]
    loose = [it for it in items if it.draw == "item"]
    layers = TOP_VISIBLE_Y - GROUND_Y + 1
    if len(standing) > layers * len(order):
        raise DataError(f"{location.name}: {len(standing)} standing blocks do not fit in its "
                        f"{len(order)} interior columns")
    draws = [(it, location.name, *floor_spots[i]) for i, it in enumerate(in_floor)]
    on_column: dict[Column, list[Item]] = {}
    for i, it in enumerate(standing):
        on_column.setdefault(order[i % len(order)], []).append(it)
        draws.append((it, location.name, *order[i % len(order)]))
    low = [c for c in order if len(on_column.get(c, ())) == 1 and collision_top(on_column[c][0].malmo_type) < 1]
    item_columns = [c for c in order if c not in on_column] + low or order
    draws += [(it, location.name, *item_columns[j % len(item_columns)]) for j, it in enumerate(loose)]
    return draws
