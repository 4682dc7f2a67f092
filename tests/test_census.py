"""The world census, run on a mock over TCP, against a census counted here from the mission's own
draws: the drawing replayed block by block in document order (later draws overwrite earlier
ones; cuboids remove the items in their corner box), then each item's fate read off its column."""

from __future__ import annotations

import pytest
from lxml import etree

from clt_world.blocks import collision_top
from harness.config import MissionConfig
from harness.experiment.census import FATES, MARGIN, census_lines, take_census
from harness.report.mission_map import render, top_view
from mission_xml import build_mission
from mission_xml.xmltree import MALMO_NS

PAPER_EXACT = MissionConfig(placement="authors_exact", terrain="authors")
NS = f"{{{MALMO_NS}}}"


def replayed(xml: str):
    """The final block of every drawn cell, and each DrawItem with whether a later cuboid's corner
    box (strict, Malmo's DrawCuboid) removed it."""
    cells: dict[tuple[int, int, int], str] = {}
    items: list[list] = []
    for el in etree.fromstring(xml.encode()).find(f".//{NS}DrawingDecorator"):
        tag = etree.QName(el).localname
        if tag == "DrawItem":
            items.append([el.get("type"), int(el.get("x")), int(el.get("y")), int(el.get("z")), False])
        elif tag == "DrawBlock":
            cells[int(el.get("x")), int(el.get("y")), int(el.get("z"))] = el.get("type")
        elif tag == "DrawCuboid":
            a = [int(el.get(k)) for k in ("x1", "y1", "z1", "x2", "y2", "z2")]
            lo, hi = [min(a[i], a[i + 3]) for i in range(3)], [max(a[i], a[i + 3]) for i in range(3)]
            for it in items:     # the item's box: 0.25 wide from the cell's centre, 0.5..0.75 up
                x, y, z = it[1] + 0.5, it[2] + 0.5, it[3] + 0.5
                if x + 0.125 > lo[0] and x - 0.125 < hi[0] and y + 0.25 > lo[1] and y < hi[1] \
                        and z + 0.125 > lo[2] and z - 0.125 < hi[2]:
                    it[4] = True
            for x in range(lo[0], hi[0] + 1):
                for y in range(lo[1], hi[1] + 1):
                    for z in range(lo[2], hi[2] + 1):
                        cells[x, y, z] = el.get("type")
    return cells, items


def boxes(block: str) -> list[list[float]]:
    """The block's collision boxes in its default state (minecraft-data 1.11)."""
    import minecraft_data

    shapes = minecraft_data("1.11.2").blockCollisionShapes
    ids = shapes["blocks"].get(block)
    return [] if ids is None else shapes["shapes"][str(ids[0] if isinstance(ids, list) else ids)]


def top_under_item(block: str) -> float:
    """How high the block's boxes under a drawn item's footprint (0.375..0.625 sideways) reach."""
    return max((b[4] for b in boxes(block) if b[3] > 0.375 and b[0] < 0.625 and b[5] > 0.375 and b[2] < 0.625),
               default=0.0)


def expected_fate(cells, item) -> str:
    """removed; covered (inside a block's box: pushed out, onto its top or off: hidden or moved);
    on a block a block high (hidden); or on the ground in its column (seen)."""
    kind, x, y, z, removed = item
    if removed:
        return "removed"
    own = top_under_item(cells.get((x, y, z), "air"))
    if own > 0.5:                                             # meets the item's box, 0.5..0.75 up
        return "covered"
    rests = y + own if own > 0 or y == 4 else 4 + top_under_item(cells.get((x, 4, z), "air"))
    return "hidden" if rests >= 5.0 else "seen"               # item_obs from the ground: |dy| < 1


@pytest.fixture(scope="module")
def mock():
    """A mock for censuses: it runs a census's ticks in one Step."""
    from harness.experiment.census import census_service

    with census_service() as address:
        yield address


@pytest.fixture(scope="module")
def low_census(world, mock):
    xml = build_mission(world, PAPER_EXACT, map_name="low", seed=0)
    return xml, take_census(xml, world.town, "low", *mock)


def test_each_item_ends_where_its_draws_say(low_census):
    xml, census = low_census
    cells, items = replayed(xml)
    assert len(census.items) == len(items)
    for found, item in zip(census.items, items):
        want = expected_fate(cells, item)
        assert (found.type, found.x, found.y, found.z) == tuple(item[:4])
        assert found.fate in (("hidden", "moved") if want == "covered" else (want,)), (item, found)
    fates = {f.fate for f in census.items}
    assert {"seen", "hidden", "moved"} <= fates          # the authors' house hides and pushes items


def test_per_location_counts_are_the_drawings(world, low_census):
    xml, census = low_census
    cells, items = replayed(xml)
    blocks = [(el.get("type"), int(el.get("x")), int(el.get("y")), int(el.get("z")))
              for el in etree.fromstring(xml.encode()).iter(f"{NS}DrawBlock")]
    for loc, counted in zip(world.town.locations("low"), census.locations):
        assert counted.location == loc.name
        mine = [it for it in items if loc.rect.contains(it[1] + 0.5, it[3] + 0.5)]
        assert counted.items_drawn == len(mine) == sum(counted.items[f] for f in FATES)
        inside = [b for b in blocks if loc.rect.contains(b[1], b[3])]
        assert counted.blocks_drawn == len(inside)
        assert counted.blocks_left == sum(1 for t, x, y, z in inside if cells[x, y, z] == t)
        r = loc.rect
        floating = sum(1 for x in range(int(r.xmin) - MARGIN, int(r.xmax) + MARGIN + 1)
                       for z in range(int(r.zmin) - MARGIN, int(r.zmax) + MARGIN + 1)
                       if r.contains(x + 0.5, z + 0.5) and collision_top(cells.get((x, 5, z), "air")) > 0
                       and collision_top(cells.get((x, 4, z), "air")) == 0)
        assert counted.floating == floating
        on_ground = {f.type for f in census.items if f.fate in ("seen", "moved") and r.contains(f.at[0], f.at[2], MARGIN)}
        assert on_ground <= set(counted.types_seen)
    assert census.totals()["floating"] > 0                # blocks at y = 5 over nothing float


def test_a_cuboid_drawn_after_items_removes_them_in_the_census(world, mock):
    xml = build_mission(world, PAPER_EXACT, map_name="low", seed=3)
    root = etree.fromstring(xml.encode())
    decorator = root.find(f".//{NS}DrawingDecorator")
    church = world.town.location("church").rect
    etree.SubElement(decorator, f"{NS}DrawCuboid", x1=str(int(church.xmin)), y1="4", z1=str(int(church.zmin)),
                     x2=str(int(church.xmax)), y2="6", z2=str(int(church.zmax)), type="air")
    xml = etree.tostring(root, encoding="unicode")
    census = take_census(xml, world.town, "low", *mock)
    cells, items = replayed(xml)
    church_count = next(c for c in census.locations if c.location == "church")
    removed = [it for it in items if it[4]]
    assert removed and church_count.items["removed"] == len(removed) == church_count.items_drawn - sum(
        1 for it in items if not it[4] and church.contains(it[1] + 0.5, it[3] + 0.5))
    assert [f.fate == "removed" for f in census.items] == [it[4] for it in items]


def test_the_census_prints_and_the_map_marks_hidden_and_removed_items(world, low_census, tmp_path):
    xml, census = low_census
    lines = census_lines(census)
    assert lines[0].split()[:6] == ["location", "items", "seen", "moved", "hidden", "removed"]
    assert [line.split()[0] for line in lines[2:8]] == [loc.name for loc in world.town.locations("low")]
    t = census.totals()
    assert lines[-1].split()[:6] == ["all", *(str(t[k]) for k in ("drawn", "seen", "moved", "hidden", "removed"))]
    import matplotlib.pyplot as plt

    png = render(top_view(xml, world.town.extent), world.town.locations("low"), tmp_path / "map.png", "low", census)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    from harness.report.mission_map import _mark_fates

    fig, ax = plt.subplots()
    _mark_fates(ax, census)
    labels = [h.get_label() for h in ax.collections]
    plt.close(fig)
    assert any(label.startswith(f"item hidden on a block ({t['hidden']})") for label in labels)
    assert any(label.startswith(f"item pushed out of a block, where it ended ({t['moved']})") for label in labels)
