"""The authors' files load into the expected tables, and damaged copies are refused by name."""

from __future__ import annotations

import pytest

from clt_world import DataError, load_world
from clt_world.files import check_files, data_file
from clt_world.items import load_items
from clt_world.malmo_types import rejected_types


def test_counts(world):
    assert len(world.items) == 746
    assert [len(world.town.locations(m)) for m in ("low", "medium", "high")] == [6, 12, 18]
    assert world.maze.shape == (50, 50)
    e = world.town.extent
    assert (e.xmin, e.xmax, e.zmin, e.zmax) == (-7, 229, 587, 797)
    assert world.maze.cell_size == pytest.approx((4.72, 4.2))


def test_items_are_immutable_and_keyed_by_display_name(world):
    cake = world.items["cake"]
    assert cake.malmo_type == "cake" and cake.draw == "item" and cake.method == "craft"
    assert dict(cake.ingredients) == {"milk": 3, "egg": 1, "sugar": 2, "wheat": 3}
    assert cake.survey == ("house", "house", "kitchen")
    with pytest.raises(Exception):
        cake.name = "pie"  # frozen
    with pytest.raises(TypeError):
        world.items["cake"] = cake  # the table is read-only
    order = [it.name for it in world.items.items_in_order]
    assert order[:2] == ["acacia boat", "acacia door"] and order == list(world.items)


def test_methods_cover_every_row(world):
    methods = {it.method for it in world.items.values()}
    assert methods <= {"craft", "smelt", "brew", "drop", "spawn", "gather", "empty"}
    assert sum(1 for it in world.items.values() if it.method == "empty") == 21


def test_shared_malmo_types_stay_distinguishable(world):
    wool = world.items.names_of_type("wool")
    assert len(wool) == 16 and "orange wool" in wool
    assert world.items.names_of_type("wool", colour="ORANGE") == ("orange wool",)
    assert world.items["orange wool"].colour == "ORANGE"
    assert world.items["light gray wool"].colour == "SILVER"
    assert world.items.names_of_type("planks", variant="spruce") == ("spruce planks",)
    # names without colour information stay ambiguous, as the authors' sightings were
    assert len(world.items.names_of_type("spawn_egg")) == 42


def test_every_ingredient_is_an_item(world):
    for it in world.items.values():
        for ing, count in it.ingredients:
            assert ing in world.items and count >= 0


def test_malmo_rejects_exactly_one_type(world):
    rejected = rejected_types(world.items)
    assert [(r.name, r.malmo_type) for r in rejected] == [("end crystal", "end_crystal")]


def test_survey_locations_exist_on_their_map(world):
    for k, m in enumerate(("low", "medium", "high")):
        names = {loc.name for loc in world.town.locations(m)}
        assert {it.survey[k] for it in world.items.values()} <= names


def test_corrupted_file_is_refused_by_name(clt_copy):
    path = clt_copy / "truth.xlsx"
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))
    with pytest.raises(DataError, match=r"truth\.xlsx: SHA-256 .* does not match d18129df"):
        load_items(clt_copy)
    bad = {st.name: st.ok for st in check_files(clt_copy)}
    assert bad == {"truth.xlsx": False, "map.xlsx": True, "maze.xlsx": True, "conceptnet.xlsx": True}


def test_missing_file_is_named(clt_copy):
    (clt_copy / "maze.xlsx").unlink()
    with pytest.raises(DataError, match=r"maze\.xlsx: missing"):
        load_world(clt_copy)


def test_directory_without_sha256sums_uses_the_projects_digests(clt_copy):
    (clt_copy / "SHA256SUMS").unlink()
    assert data_file(clt_copy, "map.xlsx").name == "map.xlsx"
    (clt_copy / "map.xlsx").write_bytes(b"not the authors' file")
    with pytest.raises(DataError, match=r"map\.xlsx: SHA-256 .*clt-planning\.sha256"):
        data_file(clt_copy, "map.xlsx")


def test_unverified_garbage_is_still_a_clear_error(clt_copy):
    (clt_copy / "map.xlsx").write_bytes(b"garbage")
    with pytest.raises(DataError, match=r"map\.xlsx: not a readable xlsx workbook"):
        from clt_world.town import load_town
        load_town(clt_copy, verify=False)


def test_location_lookup(world):
    town = world.town
    house = town.location("house")
    assert house.entrance == (168, 698) and house.middle == (169, 690)
    assert town.location_at(169, 690, "low").name == "house"
    assert town.location_at(160, 690, "low").name == "house"  # within the 3-block margin
    assert town.location_at(0, 0, "low") is None
    assert town.location_at(28, 652, "low") is None          # the farm is not on the low map
    assert town.location_at(28, 652, "medium").name == "farm"
    points = dict(house.search_points())
    assert points["north"] == (169, 686) and points["west"] == (167, 690)


def test_location_lookup_is_the_last_grown_rectangle_holding_the_point(world):
    """The filed lookup agrees with trying every location of the map in map.xlsx order, at
    points in, near and between the locations (rectangle edges and the squares' borders)."""
    import random

    town, rng = world.town, random.Random(7)
    e = town.extent
    edges = [v for loc in town.all_locations for v in (loc.rect.xmin, loc.rect.xmax)]
    for _ in range(3000):
        x = rng.choice([rng.uniform(e.xmin - 5, e.xmax + 5), rng.choice(edges) + rng.choice([-3, -3.0001, 0, 3])])
        z = rng.uniform(e.zmin - 5, e.zmax + 5)
        for map_name in ("low", "medium", "high", None):                  # None: any map's
            on_map = town.all_locations if map_name is None else town.locations(map_name)
            for margin in (0.0, 3.0, 5.5):
                every = [loc for loc in on_map if loc.rect.contains(x, z, margin)]
                assert town.location_at(x, z, map_name, margin) == (every[-1] if every else None), (x, z)


def test_maze_cells_round_trip(world):
    maze = world.maze
    for r, c in maze.free_cells[::37]:
        x, z = maze.centre((int(r), int(c)))
        assert maze.cell_of(x, z) == (r, c)
    assert maze.cell_of(-100, 10_000) == (49, 0)   # outside: clamped to the border
    cell = maze.nearest_free(-7, 587)              # the blocked corner
    assert maze.is_free(cell) and cell == (1, 1)
