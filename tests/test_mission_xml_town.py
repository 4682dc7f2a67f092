"""The built town (walls, floors, open entrances, scenery that is no item) and the authors'
terrain edits of the file world, read back from the generated XML."""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest
from mission_xml_parse import cuboids, find, parse

from clt_world.mission_terms import FLOOR_Y, GROUND_Y
from harness.config import MissionConfig
from mission_xml import build_mission, exit_markers
from mission_xml.palette import load_palette
from mission_xml.terrain import authors_terrain
from mission_xml.town_drawing import merged_rectangles

MAPS = ("low", "medium", "high")
X0, X1, Z0, Z1 = -7, 229, 587, 797  # the town's extent (map.xlsx 'map' row)


@pytest.fixture(scope="module")
def built(world):
    return {m: parse(build_mission(world, MissionConfig(), map_name=m, seed=2)) for m in MAPS}


def _walls(root) -> tuple[np.ndarray, list[dict]]:
    """Column mask [z, x] of the DrawCuboids standing on the ground, and those cuboids."""
    mask = np.zeros((Z1 - Z0, X1 - X0), dtype=int)
    walls = [c for c in cuboids(root) if int(c["y1"]) == GROUND_Y]
    for c in walls:
        mask[int(c["z1"]) - Z0:int(c["z2"]) - Z0 + 1, int(c["x1"]) - X0:int(c["x2"]) - X0 + 1] += 1
    return mask, walls


def _inside_any_location(world, x, z) -> bool:
    return any(loc.rect.contains(x, z) for loc in world.town.all_locations)


def test_walls_stand_where_the_maze_is_blocked_outside_the_locations(world, built):
    maze = world.maze
    for m, root in built.items():
        mask, walls = _walls(root)
        assert mask.max() == 1, "wall cuboids overlap"
        for c in walls:
            assert int(c["y2"]) - int(c["y1"]) + 1 >= 2 and c["type"] == load_palette().wall.type
        for zi in range(mask.shape[0]):
            for xi in range(mask.shape[1]):
                x, z = X0 + xi, Z0 + zi
                expected = not maze.is_free(maze.cell_of(x + 0.5, z + 0.5)) and not _inside_any_location(world, x, z)
                assert bool(mask[zi, xi]) == expected, (m, x, z)
        assert len(walls) < 200  # merged runs, not one element per column (about 20,000 wall columns)


def test_every_location_has_its_floor(world, built):
    palette = load_palette()
    for m, root in built.items():
        floors = {(c["x1"], c["z1"], c["x2"], c["z2"]): (c["type"], c.get("variant"))
                  for c in cuboids(root) if c["y1"] == c["y2"] == str(FLOOR_Y)}
        assert len(floors) == len(world.town.locations(m))
        for loc in world.town.locations(m):
            r = loc.rect
            key = tuple(str(int(v)) for v in (r.xmin, r.zmin, r.xmax, r.zmax))
            floor = palette.floor(loc.name)
            assert floors[key] == (floor.type, floor.variant), (m, loc.name)


def test_scenery_blocks_are_not_item_types(world, built):
    item_types = set(world.items.malmo_types)
    palette = load_palette()
    assert not {s.type for s in palette.visible_blocks()} & item_types
    for root in built.values():
        scenery = {c["type"] for c in cuboids(root)}
        top = find(root, ".//m:FlatWorldGenerator").get("generatorString").split(";")[1].split(",")[-1]
        scenery.add(top.removeprefix("minecraft:"))
        assert scenery == {s.type for s in palette.visible_blocks()}
        assert not scenery & item_types, scenery & item_types


def test_floors_set_locations_apart(world):
    palette = load_palette()
    ground, wall = palette.ground, palette.wall
    for loc in world.town.all_locations:
        assert palette.floor(loc.name) not in (ground, wall)
    low = [palette.floor(loc.name) for loc in world.town.locations("low")]
    assert len(set(low)) == len(low)
    locations = world.town.all_locations
    for i, a in enumerate(locations):
        for b in locations[i + 1:]:
            if palette.floor(a.name) == palette.floor(b.name):
                gap = max(b.rect.xmin - a.rect.xmax, a.rect.xmin - b.rect.xmax,
                          b.rect.zmin - a.rect.zmax, a.rect.zmin - b.rect.zmax)
                assert gap >= 20, (a.name, b.name)


def test_every_location_and_exit_is_reachable_through_open_entrances(world, built):
    for m, root in built.items():
        mask, _ = _walls(root)
        free = mask == 0
        start = find(root, ".//m:Placement")
        seen = _reachable(free, int(float(start.get("x"))) - X0, int(float(start.get("z"))) - Z0)
        for loc in world.town.locations(m):
            x, z = loc.middle
            assert seen[int(z) - Z0, int(x) - X0], (m, loc.name)
            x, z = loc.entrance
            assert seen[int(z) - Z0, int(x) - X0], (m, loc.name, "entrance")
        for e in exit_markers():
            assert seen[int(e.z) - Z0, int(e.x) - X0], (m, e)


def _reachable(free: np.ndarray, x: int, z: int) -> np.ndarray:
    """Columns reachable from (x, z) by 4-connected steps between wall-free columns."""
    seen = np.zeros_like(free)
    queue = deque([(z, x)])
    seen[z, x] = True
    while queue:
        r, c = queue.popleft()
        for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= rr < free.shape[0] and 0 <= cc < free.shape[1] and free[rr, cc] and not seen[rr, cc]:
                seen[rr, cc] = True
                queue.append((rr, cc))
    return seen


def test_merged_rectangles_cover_a_mask_exactly_once():
    rng = np.random.default_rng(0)
    for density in (0.1, 0.5, 0.9):
        mask = rng.random((23, 31)) < density
        mask[5:15, 3:20] = True  # a block that should merge
        cover = np.zeros(mask.shape, dtype=int)
        rects = merged_rectangles(mask)
        for r0, r1, c0, c1 in rects:
            cover[r0:r1 + 1, c0:c1 + 1] += 1
        assert (cover == mask).all()
    assert merged_rectangles(np.ones((4, 5), dtype=bool)) == [(0, 3, 0, 4)]
    assert merged_rectangles(np.zeros((4, 5), dtype=bool)) == []


def test_the_authors_terrain_edits_as_transcribed(world):
    high = authors_terrain(world, "high")
    assert len(high) == 200
    assert (high[4].type, high[4].x1, high[4].x2, high[4].y1, high[4].y2, high[4].z1, high[4].z2) == \
        ("fence", 109, 112, 4, 4, 781, 781)
    assert (high[-1].type, high[-1].x1, high[-1].x2, high[-1].z1, high[-1].z2) == ("grass", 63, 65, 632, 634)
    # their change_ground: range(min + 3, max - 3) over the location's map.xlsx rectangle
    for c, (name, y) in zip(high[:4], (("landfill", 3), ("garden", 3), ("garden", 4), ("farm", 3))):
        r = world.town.location(name).rect
        assert (c.x1, c.x2, c.z1, c.z2, c.y1, c.y2) == (r.xmin + 3, r.xmax - 4, r.zmin + 3, r.zmax - 4, y, y)
    assert [c.type for c in high[:4]] == ["glowstone", "dirt", "red_flower", "dirt"]
    assert len(authors_terrain(world, "low")) == 197      # no farm, no garden
    assert len(authors_terrain(world, "medium")) == 198   # the farm, no garden


def test_file_missions_draw_the_terrain_edits_in_order(world):
    root = parse(build_mission(world, MissionConfig(world="file", world_file="/saves/town"), map_name="medium", seed=0))
    edits = authors_terrain(world, "medium")
    drawn = cuboids(root)
    assert [(d["type"], int(d["x1"]), int(d["y1"]), int(d["z1"]), int(d["x2"]), int(d["y2"]), int(d["z2"]))
            for d in drawn] == [(c.type, c.x1, c.y1, c.z1, c.x2, c.y2, c.z2) for c in edits]
