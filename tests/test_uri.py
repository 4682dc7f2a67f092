"""ConceptNet URI normalisation and the authors' fallback, on names from truth.xlsx."""

from __future__ import annotations

import pytest

from harness.knowledge.authors import load_table
from harness.knowledge.uri import (concept_uri, known_concept, label_of, replace_numbers, strip_sense,
                                   trim_to_known, vector_uri)


@pytest.mark.parametrize("text, uri", [
    ("acacia boat", "/c/en/acacia_boat"),
    ("Acacia_Boat", "/c/en/acacia_boat"),
    ("the lake", "/c/en/lake"),
    ("to the post office", "/c/en/post_office"),
    ("an apple a day", "/c/en/apple_day"),
    ("the", "/c/en/the"),                       # nothing would be left: stop words kept
    ("potion of regeneration (0:22 - regeneration ii)", "/c/en/potion_of_regeneration_0_22_regeneration_ii"),
    ("/c/en/boat", "/c/en/boat"),
])
def test_concept_uri(text, uri):
    assert concept_uri(text) == uri


def test_digit_runs_become_hashes_only_for_vector_keys():
    assert vector_uri("24 hours") == "/c/en/##_hours"
    assert concept_uri("24 hours") == "/c/en/24_hours"
    assert replace_numbers("log2") == "log2"            # a single digit stays
    assert vector_uri("music disc 13") == "/c/en/music_disc_##"


def test_senses_and_labels():
    assert strip_sense("/c/en/dog/n/wn/animal") == "/c/en/dog"
    assert strip_sense("/c/en/dog") == "/c/en/dog"
    assert label_of("/c/en/post_office/n") == "post office"


def test_word_trimming_left_then_right():
    known = {"/c/en/boat", "/c/en/fence_gate", "/c/en/red"}
    assert trim_to_known("/c/en/acacia_boat", known) == "/c/en/boat"
    assert trim_to_known("/c/en/dark_oak_fence_gate", known) == "/c/en/fence_gate"
    assert trim_to_known("/c/en/red_sandstone_xyz", known) == "/c/en/red"   # from the right
    assert trim_to_known("/c/en/unknown_thing", known) is None
    assert trim_to_known("/c/en/boat", known) == "/c/en/boat"


def test_character_trimming_as_the_authors():
    known = {"/c/en/boat", "/c/en/g2", "/c/en/x", "/c/en/mell"}
    assert trim_to_known("/c/en/acacia_boat", known, "characters") == "/c/en/boat"
    assert trim_to_known("/c/en/log2", known, "characters") == "/c/en/g2"
    # reaching the last character turns to trimming from the right; one character never stands
    assert trim_to_known("/c/en/mellox", known, "characters") == "/c/en/mell"
    assert trim_to_known("/c/en/abx", known, "characters") is None


def test_character_trimming_reproduces_every_id_uri_of_the_authors(world, clt_dir):
    """Given the concepts they ended with as the known set, their get_uri applied to each of the
    746 Malmo types of truth.xlsx gives exactly conceptnet.xlsx's id_uri column."""
    table = load_table(clt_dir)
    known = set(table.concepts.values())
    for item in world.items.items_in_order:
        assert known_concept(item.malmo_type, known, "characters") == table.concept(item.name), item.name


def test_word_trimming_on_truth_names(world):
    known = {"/c/en/boat", "/c/en/door", "/c/en/stairs", "/c/en/wool", "/c/en/spawn_egg"}
    expect = {"acacia boat": "/c/en/boat", "dark oak door": "/c/en/door",
              "acacia wood stairs": "/c/en/stairs", "orange wool": "/c/en/wool",
              "evoker spawn egg": "/c/en/spawn_egg"}
    for name, uri in expect.items():
        assert name in world.items
        assert known_concept(name, known) == uri
