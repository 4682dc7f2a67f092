"""Direct retrieval levels: the authors' cached table, and the same sets built from a relation store."""

from __future__ import annotations

import gzip
import json

import pytest

from harness.config import Config, with_overrides
from harness.construal import Beliefs
from harness.knowledge.authors import authors_levels, load_table
from harness.knowledge.dump import DumpError, import_dump, read_dump
from harness.knowledge.levels import levels_from_source, location_label
from harness.knowledge.store import AT_LOCATION, RELATED_TO, Edge, RelationStore
from hand_made_store import HAND_MADE

MAPS = ("low", "medium", "high")


@pytest.fixture()
def store(tmp_path):
    with RelationStore(tmp_path / "relations.sqlite") as s:
        s.add(HAND_MADE)
        yield s


def map_axes(world, map_name):
    return tuple(world.items), tuple(loc.name for loc in world.town.locations(map_name))


@pytest.mark.parametrize("map_name", MAPS)
def test_authors_levels_load_for_every_map(world, clt_dir, map_name):
    table = load_table(clt_dir)
    items, locations = map_axes(world, map_name)
    levels = authors_levels(table, items, locations, map_name)
    assert sorted(levels) == [0, 1, 2]
    assert set(table.locations[("low", "medium", "high").index(map_name)]) == set(locations)
    assert len(locations) == {"low": 6, "medium": 12, "high": 18}[map_name]
    for level in levels.values():
        assert level.items == items and level.locations == locations
    # not cumulative: a location is listed at one hop at most
    assert not (levels[0].matrix & levels[1].matrix).any()
    assert not ((levels[0].matrix | levels[1].matrix) & levels[2].matrix).any()
    assert levels[0].locations_of("acacia boat") == ("lake",)


def test_authors_levels_on_the_high_map(world, clt_dir):
    levels = authors_levels(load_table(clt_dir), *map_axes(world, "high"), "high")
    assert set(levels[1].locations_of("acacia door")) == {"house", "garden", "bedroom"}
    assert levels[0].to_dict()["acacia door"] == ("school", "office", "library")  # in map order


@pytest.mark.parametrize("map_name", MAPS)
def test_store_levels_equal_the_authors_on_the_items_the_store_covers(world, clt_dir, store, map_name):
    table = load_table(clt_dir)
    items, locations = map_axes(world, map_name)
    concepts = [table.concept(it) for it in items]
    built = levels_from_source(store, items, concepts, locations, max_hops=2)
    expected = authors_levels(table, items, locations, map_name)
    covered = [it for it, c in zip(items, concepts) if c in ("/c/en/boat", "/c/en/door")]
    assert len(covered) >= 10                       # every boat and door of truth.xlsx
    for h in range(3):
        for item in items:
            want = set(expected[h].locations_of(item)) if item in covered else set()
            assert set(built[h].locations_of(item)) == want, (map_name, h, item)


def test_store_levels_outgoing_relatedto_only_as_the_authors(world, store):
    items, locations = ("boat",), map_axes(world, "high")[1]
    symmetric = levels_from_source(store, items, ["/c/en/boat"], locations, 2)
    outgoing = levels_from_source(store, items, ["/c/en/boat"], locations, 2, symmetric=False)
    assert symmetric[1].locations_of("boat") and not outgoing[1].locations_of("boat")
    assert outgoing[0] == symmetric[0]


def test_location_labels_drop_one_determiner():
    assert location_label("The Post Office") == "post office"
    assert location_label("your house") == "house"
    assert location_label("church") == "church"
    assert location_label("a") == "a"


def write_dump(path, lines):
    with gzip.open(path, "wt", encoding="utf-8") as fh:
        for line in lines:
            fh.write("\t".join(line) + "\n")
    return path


def info(weight=1.0):
    return json.dumps({"dataset": "/d/conceptnet/4/en", "license": "cc:by/4.0", "sources": [],
                       "surfaceText": None, "weight": weight})


DUMP = [
    ("/a/[/r/AtLocation/,/c/en/boat/n/,/c/en/lake/]", "/r/AtLocation", "/c/en/boat/n", "/c/en/lake", info(2.0)),
    ("/a/[/r/RelatedTo/,/c/en/sail/,/c/en/boat/]", "/r/RelatedTo", "/c/en/sail", "/c/en/boat/n/wn", info()),
    ("/a/[/r/RelatedTo/,/c/en/boat/,/c/fr/bateau/]", "/r/RelatedTo", "/c/en/boat", "/c/fr/bateau", info()),
    ("/a/[/r/IsA/,/c/en/boat/,/c/en/vessel/]", "/r/IsA", "/c/en/boat", "/c/en/vessel", info()),
    ("/a/[/r/AtLocation/,/c/de/boot/,/c/en/lake/]", "/r/AtLocation", "/c/de/boot", "/c/en/lake", info()),
    ("/a/[/r/AtLocation/,/c/en/sail/,/c/en/post_office/]", "/r/AtLocation", "/c/en/sail", "/c/en/post_office",
     info()),
]


def test_dump_keeps_english_atlocation_and_relatedto_senses_stripped(tmp_path):
    path = write_dump(tmp_path / "conceptnet-assertions-5.7.0.csv.gz", DUMP)
    edges = list(read_dump(path))
    assert edges == [Edge(AT_LOCATION, "/c/en/boat", "/c/en/lake", "lake", 2.0),
                     Edge(RELATED_TO, "/c/en/sail", "/c/en/boat", "boat", 1.0),
                     Edge(AT_LOCATION, "/c/en/sail", "/c/en/post_office", "post office", 1.0)]
    with RelationStore(tmp_path / "s.sqlite") as s:
        assert import_dump(path, s) == 3
        assert import_dump(path, s) == 0              # the same file is imported once
        assert s.related("/c/en/boat") == ["/c/en/sail"] and s.related("/c/en/boat", symmetric=False) == []
        assert s.location_labels("/c/en/sail") == ["post office"]


def test_dump_format_errors_name_the_line(tmp_path):
    path = write_dump(tmp_path / "bad.csv.gz", [DUMP[0], ("/a/x", "/r/AtLocation", "/c/en/boat")])
    with pytest.raises(DumpError, match=r"bad\.csv\.gz:2: 3 tab-separated fields"):
        list(read_dump(path))


def test_build_knowledge_from_a_dump(world, tmp_path):
    from harness.knowledge.build import build_knowledge

    path = write_dump(tmp_path / "dump.csv.gz", DUMP)
    cfg = with_overrides(Config(), knowledge={"levels": "store", "dump": path,
                                              "cache": tmp_path / "cn.sqlite",
                                              "vectors_cache": tmp_path / "vectors"})
    knowledge = build_knowledge(world, "high", cfg)
    assert knowledge.direct_level(0).locations_of("acacia boat") == ("lake",)
    assert knowledge.direct_level(1).locations_of("acacia boat") == ("post office",)
    assert knowledge.direct_level(2).to_dict() == {}
    assert isinstance(knowledge.direct_level(0), Beliefs)
