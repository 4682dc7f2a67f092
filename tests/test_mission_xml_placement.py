"""Items in the mission: every drawable truth.xlsx row once, inside its survey location, where
``item_placements`` says; the skipped ones are exactly the rejected and hazard types."""

from __future__ import annotations

import random
from collections import Counter

import pytest
from mission_xml_parse import drawn_items, parse

from clt_world.blocks import collision_top, is_full_cube
from clt_world.malmo_types import enumeration, rejected_types
from clt_world.mission_terms import FLOOR_Y, GROUND_Y
from harness.config import MissionConfig
from mission_xml import build_mission, item_placements, skipped_items
from mission_xml.authors_placement import authors_draws
from mission_xml.geometry import INTERIOR_MARGIN
from mission_xml.placement import interior_columns
from mission_xml.skips import hazards

MAPS = ("low", "medium", "high")


@pytest.fixture(scope="module")
def drawn(world):
    """What the built missions really draw, for two seeds per map."""
    return {(m, s): drawn_items(parse(build_mission(world, MissionConfig(), map_name=m, seed=s)))
            for m in MAPS for s in (0, 5)}


@pytest.fixture(scope="module")
def drawn_both_modes(world, drawn):
    """The same for the authors' one_per_type placement too."""
    authors = MissionConfig(placement="one_per_type")
    return {**{(m, s, "every_item"): v for (m, s), v in drawn.items()},
            **{(m, s, "one_per_type"): drawn_items(parse(build_mission(world, authors, map_name=m, seed=s)))
               for m in MAPS for s in (0, 5)}}


def _interior_location(world, map_name, x, z):
    """The location whose rectangle, 3 blocks in from its edges, holds block column (x, z)."""
    hits = [loc.name for loc in world.town.locations(map_name)
            if loc.rect.contains(x, z, margin=-INTERIOR_MARGIN)]
    assert len(hits) <= 1
    return hits[0] if hits else None


def test_every_drawable_item_appears_once_inside_its_survey_location(world, drawn):
    skipped = {s.name for s in skipped_items(world.items)}
    for (m, seed), elements in drawn.items():
        k = MAPS.index(m)
        expected: dict[tuple, Counter] = {}
        for it in world.items.items_in_order:
            if it.name not in skipped:
                key = ("DrawItem" if it.draw == "item" else "DrawBlock", it.malmo_type, it.colour, it.variant)
                expected.setdefault(key, Counter())[it.survey[k]] += 1
        found: dict[tuple, Counter] = {}
        for d in elements:
            found.setdefault((d.tag, d.type, d.colour, d.variant), Counter())[
                _interior_location(world, m, d.x, d.z)] += 1
        assert found == expected, (m, seed)
        assert len(elements) == 746 - len(skipped) == 721


def test_blocks_never_share_a_position_and_items_stay_visible(drawn_both_modes):
    for key, elements in drawn_both_modes.items():
        blocks = {(d.x, d.y, d.z): d.type for d in elements if d.tag == "DrawBlock"}
        assert len(blocks) == sum(1 for d in elements if d.tag == "DrawBlock"), key
        standing: dict[tuple[int, int], list[str]] = {}
        for (x, y, z), kind in blocks.items():
            assert y in (FLOOR_Y, GROUND_Y, GROUND_Y + 1), key  # within block_obs from the ground
            if y == FLOOR_Y:
                assert is_full_cube(kind), (key, kind)           # set into the floor: walked over
            else:
                standing.setdefault((x, z), []).append(kind)
            if y == GROUND_Y + 1:
                assert (x, GROUND_Y, z) in blocks, key           # stacked blocks stand on one
        for d in elements:
            if d.tag == "DrawItem":
                under = standing.get((d.x, d.z), [])
                assert d.y == GROUND_Y + len(under), key         # drawn on top of the column
                # it comes to rest low enough for item_obs (less than one block up) to see it
                assert len(under) <= 1 and all(collision_top(k) < 1 for k in under), (key, under)


def test_crowded_locations_stand_each_block_on_its_own_column(world):
    placed = item_placements(world, "low", 0)
    house = [p for p in placed if p.location == "house" and p.draw == "block" and p.y > FLOOR_Y]
    assert len(house) > 100                                      # the low map's house is crowded
    assert all(p.y == GROUND_Y for p in house)                   # yet no block stands on another
    assert any(p.y == FLOOR_Y for p in placed if p.location == "house")


def test_standing_blocks_take_the_search_points_last(world, drawn):
    for (m, _), elements in drawn.items():
        blocks = {(d.x, d.z) for d in elements if d.tag == "DrawBlock" and d.y >= GROUND_Y}
        for loc in world.town.locations(m):
            interior = set(interior_columns(loc))
            points = {(int(x), int(z)) for label, (x, z) in loc.search_points() if label != "entrance"}
            if points & blocks:   # only once every other interior column holds a standing block
                assert interior - points <= blocks, (m, loc.name)


def test_colour_and_variant_come_from_the_display_name(drawn):
    elements = drawn[("low", 0)]
    assert sum(1 for d in elements if (d.type, d.colour) == ("stained_glass", "ORANGE")) == 1
    assert sum(1 for d in elements if (d.type, d.variant) == ("planks", "spruce")) == 1
    assert {d.colour for d in elements if d.type == "wool"} == {
        "WHITE", "ORANGE", "MAGENTA", "LIGHT_BLUE", "YELLOW", "LIME", "PINK", "GRAY", "SILVER", "CYAN", "PURPLE",
        "BLUE", "BROWN", "GREEN", "RED", "BLACK"}


def test_the_skipped_items_are_exactly_the_rejected_and_hazard_types(world, drawn):
    hazard_types = {h.malmo_type for h in hazards()}
    expected = {r.name for r in rejected_types(world.items)} | {
        it.name for it in world.items.values() if it.malmo_type in hazard_types}
    assert {s.name for s in skipped_items(world.items)} == expected
    assert {"end crystal", "water", "lava", "cobweb", "white shulker box", "black shulker box"} <= expected
    for elements in drawn.values():
        assert not {d.type for d in elements} & (hazard_types | {"end_crystal"})


def test_the_hazard_list_covers_what_traps_or_kills():
    types = {h.malmo_type for h in hazards()}
    shulker_boxes = {t for t in enumeration("BlockType") if t.endswith("_shulker_box")}
    assert len(shulker_boxes) == 16 and shulker_boxes <= types
    assert {"water", "lava", "web"} <= types
    authors = {h.malmo_type for h in hazards() if h.authors}
    assert authors == {"water", "lava", "web"} | shulker_boxes - {"black_shulker_box"}


def test_item_placements_is_what_the_mission_draws(world, drawn):
    for (m, seed), elements in drawn.items():
        placed = item_placements(world, m, seed)
        assert [(("DrawItem" if p.draw == "item" else "DrawBlock"), p.malmo_type, p.x, p.y, p.z, p.colour, p.variant)
                for p in placed] == [(d.tag, d.type, d.x, d.y, d.z, d.colour, d.variant) for d in elements]
        assert all(world.town.location(p.location).rect.contains(p.x, p.z, margin=-INTERIOR_MARGIN) for p in placed)


def test_item_placements_is_pure_and_leaves_the_global_generator_alone(world):
    random.seed(99)
    expected_next = random.random()
    random.seed(99)
    item_placements.cache_clear()
    first = item_placements(world, "medium", 4)
    assert random.random() == expected_next
    item_placements.cache_clear()
    assert item_placements(world, "medium", 4) == first
    assert item_placements(world, "medium", 5) != first
    assert item_placements(world, "high", 4) != first


def test_one_per_type_reproduces_the_authors_positions(world):
    # (type, x, z) from running the authors' published get_xz/get_DrawItem/get_DrawBlock logic
    # (models/malmo.py, pRan = 0) on their truth.xlsx and map.xlsx
    theirs = {(d[0].malmo_type, d[2], d[3]) for d in authors_draws(world, "low", 0)}
    assert {("acacia_boat", 171, 690), ("acacia_door", 80, 767), ("apple", 167, 688), ("acacia_fence", 78, 768),
            ("acacia_fence_gate", 170, 693), ("acacia_stairs", 167, 689), ("wool", 72, 611),
            ("yellow_flower", 145, 614)} <= theirs
    high7 = {(d[0].malmo_type, d[2], d[3]) for d in authors_draws(world, "high", 7)}
    assert {("acacia_boat", 32, 683), ("acacia_door", 140, 648), ("yellow_flower", 210, 760)} <= high7


@pytest.mark.parametrize("map_name, seed", [("low", 0), ("medium", 3), ("high", 7)])
def test_one_per_type_keeps_their_positions_unless_a_draw_could_not_be_seen_there(world, map_name, seed):
    draws = authors_draws(world, map_name, seed)
    placed = item_placements(world, map_name, seed, "one_per_type")
    assert [p.malmo_type for p in placed] == [d[0].malmo_type for d in draws]   # their order
    moved = [(d, p) for d, p in zip(draws, placed) if (d[2], d[3]) != (p.x, p.z)]
    assert len(moved) < 0.1 * len(placed)
    blocks = {}
    for p in placed:
        if p.draw == "block" and p.y >= GROUND_Y:
            blocks.setdefault((p.x, p.z), []).append(p.malmo_type)
    for d, p in moved:
        under = blocks.get((d[2], d[3]), [])
        if p.draw == "block":
            assert len(under) == 2                        # their column was full to the visible top
        else:                                             # an item there would rest out of sight
            assert len(under) >= 2 or any(collision_top(k) >= 1 for k in under)
        interior = interior_columns(world.town.location(p.location))
        assert (p.x, p.z) in interior


def test_one_per_type_draws_each_type_once_and_loses_nothing(world):
    placed = item_placements(world, "medium", 2, "one_per_type")
    kinds = [(p.malmo_type, p.draw) for p in placed]
    assert len(kinds) == len(set(kinds)) == 367  # 374 types they drew, less end_crystal and 6 of our hazards
    blocks = [(p.x, p.y, p.z) for p in placed if p.draw == "block"]
    assert len(set(blocks)) == len(blocks)
    item_types = [p.malmo_type for p in placed if p.draw == "item"]
    assert item_types == sorted(item_types)  # their order: sorted names
    for p in placed:
        below = sum(1 for b in placed if b.draw == "block" and (b.x, b.z) == (p.x, p.z) and GROUND_Y <= b.y < p.y)
        if p.draw == "block" and p.y == FLOOR_Y:
            assert is_full_cube(p.malmo_type)
        else:
            assert p.y == GROUND_Y + below
