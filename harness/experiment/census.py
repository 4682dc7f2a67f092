"""The census of a mission's world: where its drawing really leaves each item, as an agent on the
ground sees it.

It is counted by running the mission, not predicted from it: in Malmo (and in the mock, which
follows Malmo's drawing and vanilla's item physics) a later ``DrawCuboid`` removes the items in
its box, a later ``DrawBlock`` leaves an item inside the block, which pushes it out, mostly onto
the block's top, and blocks drawn at y = 5 float at head height. The census starts the mission
with three additions (:func:`census_mission`): the agent on a platform high above the middle of
the town, out of reach of every item; a NearbyEntities range that lists every item; and an
absolute Grid over each location of the map (its rectangle grown by the sighting margin, y 3..6).
After :data:`CENSUS_TICKS` ticks, when every drawn item has settled, each DrawItem is matched to
the item of its type now nearest its drawn column, and sorted:

- seen: on the ground (``|y - 4| < 1``, so ``item_obs`` reaches it from the ground), in its column;
- moved: on the ground elsewhere (pushed out of a block and off it);
- hidden: higher (on a block's top: out of a ``yrange`` 1 range from the ground);
- removed: gone (cleared by a later cuboid, line or sphere).

Per location it also counts the DrawBlocks and how many are still there, the floating blocks (a
block with a collision box at head height, y 5, over a column free at the feet, y 4) and the Malmo
types an agent on the ground can see there: the items seen or moved into it and every block in
``block_obs`` reach (y 3..5), scenery included.
"""

from __future__ import annotations

import logging
import math
from collections import defaultdict
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field

from lxml import etree

from clt_world.blocks import collision_top
from clt_world.mission_terms import FLOOR_Y, GROUND_Y, MALMO_NS
from clt_world.town import Location, Town
from harness.config import BackendConfig

log = logging.getLogger(__name__)

#: Ticks the census lets the world run: the longest push-out and fall of a drawn item takes ~40.
CENSUS_TICKS = 100
#: The sighting margin around a location's rectangle (the agent's location lookup).
MARGIN = 3
RANGE_NAME = "census_items"
GRID_PREFIX = "census_"
#: y range of the location grids: the floor, the feet, the head and the block above.
GRID_Y = (FLOOR_Y, FLOOR_Y + 3)
#: The census agent stands this high over the town, on a block drawn for it.
PLATFORM_Y = 40
OUTSIDE = "(outside the locations)"
FATES = ("seen", "moved", "hidden", "removed")

_NS = f"{{{MALMO_NS}}}"


@dataclass(frozen=True)
class DrawnItem:
    """One DrawItem of the mission, and where the census found it."""
    type: str
    x: int
    y: int
    z: int
    location: str                 # the location whose rectangle holds the drawn column
    fate: str = "removed"         # one of FATES
    at: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class LocationCensus:
    location: str
    items: dict[str, int]          # fate -> count, of the items drawn in the location
    blocks_drawn: int              # DrawBlocks in the location
    blocks_left: int               # of those, still there (not drawn over by a later object)
    floating: int                  # columns with a block at head height over a free column
    types_seen: tuple[str, ...]    # Malmo types seen from the ground there (items and blocks)

    @property
    def items_drawn(self) -> int:
        return sum(self.items.values())


@dataclass(frozen=True)
class Census:
    map_name: str
    locations: tuple[LocationCensus, ...]
    items: tuple[DrawnItem, ...] = field(repr=False)

    def totals(self) -> dict[str, int]:
        """Drawn, seen, moved, hidden and removed items; blocks drawn and floating, over the map."""
        out = {"drawn": 0, **{f: 0 for f in FATES}, "blocks": 0, "floating": 0}
        for loc in self.locations:
            out["drawn"] += loc.items_drawn
            for f in FATES:
                out[f] += loc.items.get(f, 0)
            out["blocks"] += loc.blocks_drawn
            out["floating"] += loc.floating
        return out

    def types_seen(self) -> frozenset[str]:
        """Every Malmo type an agent on the ground can see in some location of the map."""
        return frozenset(t for loc in self.locations for t in loc.types_seen)


# --------------------------------------------------------------------------- the census mission

def _bounds(loc: Location) -> tuple[int, int, int, int]:
    r = loc.rect
    return (math.floor(r.xmin) - MARGIN, math.floor(r.xmax) + MARGIN,
            math.floor(r.zmin) - MARGIN, math.floor(r.zmax) + MARGIN)


def census_mission(mission_xml: str, town: Town, map_name: str) -> str:
    """The mission with the census's agent, entity range and location grids (see the module)."""
    root = etree.fromstring(mission_xml.encode("utf-8"))
    e = town.extent
    cx, cz = math.floor((e.xmin + e.xmax) / 2), math.floor((e.zmin + e.zmax) / 2)
    decorator = root.find(f".//{_NS}DrawingDecorator")
    if decorator is None:
        raise ValueError("the mission has no DrawingDecorator to take a census of")
    etree.SubElement(decorator, f"{_NS}DrawBlock", x=str(cx), y=str(PLATFORM_Y), z=str(cz), type="barrier")
    placement = root.find(f".//{_NS}AgentStart/{_NS}Placement")
    if placement is None:
        raise ValueError("the mission's AgentStart has no Placement")
    placement.set("x", f"{cx + 0.5}")
    placement.set("y", f"{PLATFORM_Y + 1}")
    placement.set("z", f"{cz + 0.5}")
    handlers = root.find(f".//{_NS}AgentHandlers")
    assert handlers is not None
    entities = handlers.find(f"{_NS}ObservationFromNearbyEntities")
    if entities is None:
        entities = etree.SubElement(handlers, f"{_NS}ObservationFromNearbyEntities")
    half = max(e.xmax - e.xmin, e.zmax - e.zmin) + 10
    etree.SubElement(entities, f"{_NS}Range", name=RANGE_NAME, xrange=f"{half:g}", yrange=f"{PLATFORM_Y + 10}",
                     zrange=f"{half:g}")
    grids = handlers.find(f"{_NS}ObservationFromGrid")
    if grids is None:
        grids = etree.SubElement(handlers, f"{_NS}ObservationFromGrid")
    for i, loc in enumerate(town.locations(map_name)):
        x0, x1, z0, z1 = _bounds(loc)
        grid = etree.SubElement(grids, f"{_NS}Grid", name=f"{GRID_PREFIX}{i}", absoluteCoords="true")
        etree.SubElement(grid, f"{_NS}min", x=str(x0), y=str(GRID_Y[0]), z=str(z0))
        etree.SubElement(grid, f"{_NS}max", x=str(x1), y=str(GRID_Y[1]), z=str(z1))
    return etree.tostring(root, encoding="unicode")


# --------------------------------------------------------------------------- counting

def count(mission_xml: str, town: Town, map_name: str, items: Sequence[dict],
          grids: dict[str, Sequence[str]]) -> Census:
    """The census of a mission from what the census mission observed: ``items``, the census
    range's entities (Malmo's JSON objects), and ``grids``, its location grids by name."""
    locations = town.locations(map_name)
    root = etree.fromstring(mission_xml.encode("utf-8"))
    draws = [el for el in root.find(f".//{_NS}DrawingDecorator") if isinstance(el.tag, str)]
    drawn_items = [_drawn(el, locations) for el in draws if el.tag == f"{_NS}DrawItem"]
    fates = _match(drawn_items, items)
    blocks = [(el.get("type"), int(el.get("x")), int(el.get("y")), int(el.get("z")))
              for el in draws if el.tag == f"{_NS}DrawBlock"]
    per_location = []
    for i, loc in enumerate(locations):
        x0, x1, z0, z1 = _bounds(loc)
        grid = grids.get(f"{GRID_PREFIX}{i}")
        if grid is None:
            raise ValueError(f"the census observation has no grid {GRID_PREFIX}{i} ({loc.name})")
        nx, nz = x1 - x0 + 1, z1 - z0 + 1

        def block(x: int, y: int, z: int) -> str:
            return grid[(y - GRID_Y[0]) * nx * nz + (z - z0) * nx + (x - x0)]

        inside = [b for b in blocks if loc.rect.contains(b[1], b[3]) and GRID_Y[0] <= b[2] <= GRID_Y[1]]
        floating = sum(1 for z in range(z0, z1 + 1) for x in range(x0, x1 + 1)
                       if loc.rect.contains(x + 0.5, z + 0.5) and collision_top(block(x, GROUND_Y + 1, z)) > 0
                       and collision_top(block(x, GROUND_Y, z)) == 0)
        seen_blocks = {name for k, name in enumerate(grid) if name and name != "air"
                       and k < (GROUND_Y + 2 - GRID_Y[0]) * nx * nz}          # y 3..5: block_obs from the ground
        seen_items = {f.type for f in fates if f.fate in ("seen", "moved") and f.at is not None
                      and loc.rect.contains(f.at[0], f.at[2], MARGIN)}
        tally: dict[str, int] = defaultdict(int)
        for f in fates:
            if f.location == loc.name:
                tally[f.fate] += 1
        per_location.append(LocationCensus(
            loc.name, {f: tally.get(f, 0) for f in FATES}, len(inside),
            sum(1 for t, x, y, z in inside if block(x, y, z) == t), floating,
            tuple(sorted(seen_blocks | seen_items))))
    outside = [f for f in fates if f.location == OUTSIDE]
    if outside:
        tally = defaultdict(int)
        for f in outside:
            tally[f.fate] += 1
        per_location.append(LocationCensus(OUTSIDE, {f: tally.get(f, 0) for f in FATES}, 0, 0, 0, ()))
    return Census(map_name, tuple(per_location), tuple(fates))


def _drawn(el: etree._Element, locations: Sequence[Location]) -> DrawnItem:
    x, y, z = int(el.get("x")), int(el.get("y")), int(el.get("z"))
    where = next((loc.name for loc in locations if loc.rect.contains(x + 0.5, z + 0.5)), OUTSIDE)
    return DrawnItem(el.get("type", ""), x, y, z, where)


def _match(drawn: list[DrawnItem], items: Sequence[dict]) -> list[DrawnItem]:
    """Each DrawItem with the item of its type nearest its drawn column (a merged stack of n
    stands for n DrawItems), nearest pairs first; what no item is left for was removed."""
    left = {k: int(e.get("quantity", 1)) for k, e in enumerate(items)}
    pairs = sorted((((e["x"] - d.x - 0.5) ** 2 + (e["z"] - d.z - 0.5) ** 2, n, k)
                    for n, d in enumerate(drawn) for k, e in enumerate(items) if e.get("name") == d.type))
    found: dict[int, int] = {}
    for _, n, k in pairs:
        if n not in found and left[k] > 0:
            found[n] = k
            left[k] -= 1
    out = []
    for n, d in enumerate(drawn):
        if n not in found:
            out.append(d)
            continue
        e = items[found[n]]
        at = (float(e["x"]), float(e["y"]), float(e["z"]))
        if abs(at[1] - GROUND_Y) >= 1.0:
            fate = "hidden"
        elif (math.floor(at[0]), math.floor(at[2])) == (d.x, d.z):
            fate = "seen"
        else:
            fate = "moved"
        out.append(DrawnItem(d.type, d.x, d.y, d.z, d.location, fate, at))
    return out


# --------------------------------------------------------------------------- running

@contextmanager
def census_service(backend: BackendConfig | None = None) -> Iterator[tuple[str, int]]:
    """Where a census runs: a mock server started for it (by default), which runs the census's
    ticks in one Step, or the first Malmo client of ``backend`` (kind malmo), in real time."""
    from harness.malmo.backends import mock_servers, services

    if backend is None or backend.kind == "mock":
        with mock_servers(1, ticks_per_step=CENSUS_TICKS) as (address,):
            yield address.host, address.port
    else:
        with services(backend, 1) as (address,):
            yield address.host, address.port


def take_census(mission_xml: str, town: Town, map_name: str, host: str, port: int) -> Census:
    """Run the census mission on the MalmoEnv service at ``host:port`` and count it."""
    from harness.malmo.client import MalmoEnvClient

    with MalmoEnvClient(host, port) as client:
        obs = client.start_mission(census_mission(mission_xml, town, map_name))
        ticks = 0
        while ticks < CENSUS_TICKS:
            result = client.step(())
            if result.done:
                raise RuntimeError(f"{host}:{port}: the census mission ended after {ticks} ticks")
            if result.fresh:
                obs = result.observation
                ticks = obs.total_time or ticks + 1
        client.quit_mission()
    items = [e for e in obs.raw.get(RANGE_NAME, ()) if "quantity" in e]
    grids = {k: v for k, v in obs.raw.items() if k.startswith(GRID_PREFIX)}
    return count(mission_xml, town, map_name, items, grids)


def census_lines(census: Census) -> list[str]:
    """The census as a table for the terminal."""
    head = f"{'location':<24}{'items':>6}{'seen':>6}{'moved':>6}{'hidden':>7}{'removed':>8}" \
           f"{'blocks':>7}{'left':>6}{'floating':>9}{'types seen':>11}"
    lines = [head, "-" * len(head)]
    for loc in census.locations:
        c = loc.items
        lines.append(f"{loc.location:<24}{loc.items_drawn:>6}{c['seen']:>6}{c['moved']:>6}{c['hidden']:>7}"
                     f"{c['removed']:>8}{loc.blocks_drawn:>7}{loc.blocks_left:>6}{loc.floating:>9}"
                     f"{len(loc.types_seen):>11}")
    t = census.totals()
    lines.append("-" * len(head))
    lines.append(f"{'all':<24}{t['drawn']:>6}{t['seen']:>6}{t['moved']:>6}{t['hidden']:>7}{t['removed']:>8}"
                 f"{t['blocks']:>7}{'':>6}{t['floating']:>9}{len(census.types_seen()):>11}")
    return lines
