"""``mission.placement: authors_exact``: the DrawItems and DrawBlocks of a built mission are the
ones the authors' ``get_missionXML`` wrote, re-derived here from their procedure (models/malmo.py
of chrismcclurg/CLT-Planning) on their truth.xlsx and map.xlsx, read directly, with Python's
generator seeded as theirs was: the same elements, types, positions, heights and order."""

from __future__ import annotations

import random
from pathlib import Path

import openpyxl
import pytest
from lxml import etree
from mission_xml_parse import cuboids, drawn_items, parse

from clt_world.malmo_types import schema_dir
from harness.config import MissionConfig
from mission_xml import build_mission
from mission_xml.terrain import authors_terrain

#: Their problemList (get_missionXML): block types their get_DrawBlock skipped without a draw.
THEIR_PROBLEMS = {"water", "lava", "web", "gray_shulker_box", "green_shulker_box", "light_blue_shulker_box",
                  "lime_shulker_box", "magenta_shulker_box", "orange_shulker_box", "pink_shulker_box",
                  "purple_shulker_box", "red_shulker_box", "silver_shulker_box", "white_shulker_box",
                  "yellow_shulker_box", "blue_shulker_box", "brown_shulker_box", "cyan_shulker_box"}
PAPER_EXACT = MissionConfig(placement="authors_exact", terrain="authors")


def _rows(path: Path) -> list[dict]:
    sheet = openpyxl.load_workbook(path, read_only=True).active
    rows = list(sheet.iter_rows(values_only=True))
    return [dict(zip(rows[0], r)) for r in rows[1:] if r[1] is not None]


def their_draws(clt_dir: Path, map_set: int, seed: int) -> list[tuple[str, str, int, int, int]]:
    """(element, type, x, y, z) as their get_missionXML writes them, pRan = 0."""
    truth = _rows(clt_dir / "truth.xlsx")
    limits = [r for r in _rows(clt_dir / "map.xlsx") if r["set"] < map_set + 1][:-1]   # the last row is 'map'
    rect = {r["loc"]: (r["xmin"], r["xmax"], r["zmin"], r["zmax"]) for r in limits}
    random.seed(seed)

    def get_xz(location: str) -> tuple[int, int]:
        xmin, xmax, zmin, zmax = rect[location]
        x = random.randint(xmin + 3, xmax - 3)
        z = random.randint(zmin + 3, zmax - 3)
        other = limits[random.randint(0, len(limits) - 1)]
        random.randint(other["xmin"] + 3, other["xmax"] - 3)
        random.randint(other["zmin"] + 3, other["zmax"] - 3)
        random.choice([0, 0, 0])
        return x, z

    out = []
    for kind, element in (("ItemType", "DrawItem"), ("BlockType", "DrawBlock")):
        rows = [r for r in truth if r["type"] == kind]
        names = [r["name"] for r in rows]
        for n, name in enumerate(sorted(set(names))):
            if kind == "BlockType" and n > 0 and name in THEIR_PROBLEMS:
                continue
            x, z = get_xz(rows[names.index(name)][f"s{map_set}_loc"])
            out.append((element, name, x, 4 if n == 0 else 5, z))
    return out


def malmo_accepts() -> dict[str, set[str]]:
    """The types Malmo's schema takes in each element (DrawBlock: BlockType; DrawItem: either)."""
    xs = "{http://www.w3.org/2001/XMLSchema}"
    tree = etree.parse(str(schema_dir() / "Types.xsd"))
    enum = {st.get("name"): {e.get("value") for e in st.iter(f"{xs}enumeration")} for st in tree.iter(f"{xs}simpleType")}
    return {"DrawBlock": enum["BlockType"], "DrawItem": enum["BlockType"] | enum["ItemType"]}


@pytest.mark.parametrize("map_name, map_set, seed", [("low", 0, 0), ("low", 0, 7), ("medium", 1, 3), ("high", 2, 9)])
def test_the_mission_draws_what_their_code_wrote(world, clt_dir, map_name, map_set, seed):
    accepts = malmo_accepts()
    theirs = [d for d in their_draws(clt_dir, map_set, seed) if d[1] in accepts[d[0]]]
    root = parse(build_mission(world, PAPER_EXACT, map_name=map_name, seed=seed))
    ours = [(d.tag, d.type, d.x, d.y, d.z) for d in drawn_items(root)]
    assert ours == theirs
    assert all(d.colour is None and d.variant is None for d in drawn_items(root))   # they drew defaults
    assert len(theirs) >= 370                                        # one per type, 374 less rejected ones


def test_only_types_malmo_refuses_are_left_out(world, clt_dir):
    accepts = malmo_accepts()
    refused = [d for d in their_draws(clt_dir, 0, 0) if d[1] not in accepts[d[0]]]
    assert [d[1] for d in refused] == ["end_crystal"]
    ours = drawn_items(parse(build_mission(world, PAPER_EXACT, map_name="low", seed=0)))
    assert "end_crystal" not in {d.type for d in ours}


def test_their_terrain_comes_first_then_the_items_then_the_blocks(world):
    root = parse(build_mission(world, PAPER_EXACT, map_name="high", seed=1))
    tags = [etree.QName(el).localname for el in next(root.iter(f"{{{root.nsmap[None]}}}DrawingDecorator"))]
    first_item, first_block = tags.index("DrawItem"), tags.index("DrawBlock")
    assert "DrawCuboid" not in tags[first_item:]                     # every cuboid (town, terrain) before
    assert set(tags[first_item:first_block]) == {"DrawItem"} and set(tags[first_block:]) == {"DrawBlock"}
    edits = authors_terrain(world, "high")
    drawn = cuboids(root)[-len(edits):]                              # after the town's walls and floors
    assert [(c["type"], int(c["x1"]), int(c["y1"]), int(c["z2"])) for c in drawn] == \
        [(e.type, e.x1, e.y1, e.z2) for e in edits]


def test_built_worlds_draw_no_terrain_unless_asked(world):
    plain = cuboids(parse(build_mission(world, MissionConfig(placement="authors_exact"), map_name="high", seed=1)))
    edited = cuboids(parse(build_mission(world, PAPER_EXACT, map_name="high", seed=1)))
    assert len(edited) - len(plain) == len(authors_terrain(world, "high"))
    assert "glowstone" in {c["type"] for c in edited} - {c["type"] for c in plain}
