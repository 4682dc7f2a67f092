"""Properties every construal method keeps, and the authors' quirks as named options."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.construal import (Beliefs, ConstrualParams, Facts, Knowledge, MissingVectorError, apply_facts,
                               construe, initial_beliefs, revise)
from harness.construal.clustering import location_centroids
from harness.knowledge.vectors import cosine_distances

METHODS = ("none", "direct", "similarity", "clustering")


def make_knowledge(vectors: np.ndarray, items, locations, levels=None) -> Knowledge:
    missing = tuple(items[i] for i in np.flatnonzero(np.isnan(vectors).any(axis=1)))
    levels = levels or {h: Beliefs.empty(items, locations) for h in range(3)}
    return Knowledge(tuple(items), tuple(locations), levels, cosine_distances(vectors), vectors,
                     "test vectors", missing)


@st.composite
def worlds(draw):
    """Random items (some without a vector), locations, beliefs, direct levels and facts."""
    n = draw(st.integers(2, 7))
    m = draw(st.integers(1, 4))
    items = tuple(f"item{i}" for i in range(n))
    locations = tuple(f"loc{k}" for k in range(m))
    coords = st.floats(-1, 1, allow_nan=False).filter(lambda x: abs(x) > 1e-3)
    vectors = np.array(draw(st.lists(st.lists(coords, min_size=3, max_size=3), min_size=n, max_size=n)))
    index = st.integers(0, n - 1)
    for i, j in draw(st.lists(st.tuples(index, index), max_size=3)):   # items sharing a concept
        vectors[i] = vectors[j]
    for i in draw(st.sets(index, max_size=2)):
        vectors[i] = np.nan
    bools = st.lists(st.lists(st.booleans(), min_size=m, max_size=m), min_size=n, max_size=n)
    beliefs = Beliefs(items, locations, np.array(draw(bools)))
    levels = {h: Beliefs(items, locations, np.array(draw(bools))) for h in range(3)}
    pairs = st.tuples(st.sampled_from(items), st.sampled_from(locations))
    facts = Facts()
    for kind, pair in draw(st.lists(st.tuples(st.booleans(), pairs), max_size=8)):
        facts = facts.with_sighting(*pair) if kind else facts.with_failed_search(*pair)
    return make_knowledge(vectors, items, locations, levels), beliefs, facts


thresholds = st.floats(0, 2, allow_nan=False)
param_sets = st.sampled_from([ConstrualParams(), ConstrualParams.authors()])


@settings(max_examples=150, deadline=None)
@given(worlds(), thresholds, thresholds, param_sets)
def test_raising_the_similarity_threshold_never_removes_a_prediction(world, t1, t2, base):
    knowledge, beliefs, facts = world
    lo, hi = sorted((t1, t2))
    params = ConstrualParams(**{**base.__dict__, "similarity_thresholds": (lo, hi)})
    low = construe("similarity", beliefs, facts, 0, knowledge, params)
    high = construe("similarity", beliefs, facts, 1, knowledge, params)
    assert low.issubset(high)


@settings(max_examples=150, deadline=None)
@given(worlds(), st.sampled_from(METHODS), st.integers(0, 2), param_sets)
def test_facts_override_every_method(world, method, level, params):
    knowledge, beliefs, facts = world
    out = construe(method, beliefs, facts, level, knowledge, params)
    for pair in facts.failed_searches:
        assert pair not in out.pairs()
    if method == "direct" and not params.direct_uses_facts:
        # the authors' direct retrieval: the level table, failed searches removed, sightings ignored
        table = construe("direct", beliefs, Facts(), level, knowledge, params)
        assert out == apply_facts(table, Facts(failed_searches=facts.failed_searches))
    else:
        assert facts.sightings <= out.pairs()


@settings(max_examples=100, deadline=None)
@given(worlds(), st.integers(0, 2))
def test_items_without_vectors_only_keep_their_own_beliefs(world, level):
    knowledge, beliefs, _ = world
    for method in ("similarity", "clustering"):
        out = construe(method, beliefs, Facts(), level, knowledge, ConstrualParams())
        for item in knowledge.missing_vectors:
            assert out.locations_of(item) == beliefs.locations_of(item)


def test_an_item_without_a_vector_raises_an_error_naming_it():
    items, locations = ("door", "minecart"), ("X",)
    knowledge = make_knowledge(np.array([[1.0, 0.0], [np.nan, np.nan]]), items, locations)
    assert knowledge.missing_vectors == ("minecart",)
    np.testing.assert_array_equal(knowledge.vector("door"), [1.0, 0.0])
    with pytest.raises(MissingVectorError, match="'minecart' has no vector in test vectors"):
        knowledge.vector("minecart")
    with pytest.raises(KeyError, match="'boat' is not an item"):
        knowledge.vector("boat")
    # and it takes no part in clustering: no centroid from it, no prediction for it
    beliefs = Beliefs.from_dict(items, locations, {"door": ["X"], "minecart": ["X"]})
    assert len(location_centroids(beliefs, knowledge, 2.0)["X"]) == 1


def test_knowledge_refuses_an_unlisted_missing_vector():
    with pytest.raises(ValueError, match="missing_vectors"):
        Knowledge(("a", "b"), ("X",), {}, np.zeros((2, 2)), np.array([[1.0], [np.nan]]), "v", ())


# --------------------------------------------------------------------------- beliefs and facts

def test_beliefs_are_frozen_and_answer_by_name():
    b = Beliefs.from_dict(("a", "b"), ("X", "Y"), {"a": ["Y", "X"]})
    assert b.locations_of("a") == ("X", "Y") and b.items_at("X") == ("a",)
    assert b.to_dict() == {"a": ("X", "Y")}
    with pytest.raises(ValueError):
        b.matrix[0, 0] = False
    with pytest.raises(KeyError, match="'Z' .* not on this map"):
        Beliefs.from_dict(("a",), ("X",), {"a": ["Z"]})
    assert Beliefs.from_dict(("a",), ("X",), {"a": ["Z"]}, drop_unknown_locations=True).to_dict() == {}
    assert b.union(Beliefs.from_dict(("a", "b"), ("X", "Y"), {"b": ["X"]})).items_at("X") == ("a", "b")


def test_the_latest_fact_about_a_pair_wins():
    f = Facts().with_sighting("a", "X").with_failed_search("a", "X")
    assert f.failed_searches == {("a", "X")} and not f.sightings
    f = f.with_sighting("a", "X")
    assert f.sightings == {("a", "X")} and not f.failed_searches


def test_revise_adds_sightings_removes_failed_searches_and_drops_other_maps():
    b = Beliefs.from_dict(("a", "b"), ("X", "Y"), {"a": ["X"], "b": ["X"]})
    facts = Facts().with_sighting("a", "Y").with_failed_search("b", "X").with_sighting("b", "kitchen")
    assert revise(b, facts).to_dict() == {"a": ("X", "Y")}


def test_initial_beliefs_are_the_hop_0_answers():
    items, locations = ("a",), ("X", "Y")
    levels = {0: Beliefs.from_dict(items, locations, {"a": ["X"]}),
              1: Beliefs.from_dict(items, locations, {"a": ["Y"]})}
    assert initial_beliefs(make_knowledge(np.ones((1, 2)), items, locations, levels)) == levels[0]


# --------------------------------------------------------------------------- methods and quirks

ITEMS, LOCS = ("a", "b", "c"), ("X", "Y", "Z")


def test_none_is_the_beliefs_with_facts_at_every_level():
    k = make_knowledge(np.eye(3), ITEMS, LOCS)
    b = Beliefs.from_dict(ITEMS, LOCS, {"a": ["X"]})
    for level in range(3):
        assert construe("none", b, Facts().with_sighting("b", "Y"), level, k, ConstrualParams()).to_dict() \
            == {"a": ("X",), "b": ("Y",)}


def test_direct_levels_cumulative_by_default_and_per_hop_as_the_authors():
    levels = {0: Beliefs.from_dict(ITEMS, LOCS, {"a": ["X"]}),
              1: Beliefs.from_dict(ITEMS, LOCS, {"a": ["Y"]}),
              2: Beliefs.from_dict(ITEMS, LOCS, {"a": ["Z"], "b": ["Z"]})}
    k = make_knowledge(np.eye(3), ITEMS, LOCS, levels)
    b = initial_beliefs(k)
    paper = [construe("direct", b, Facts(), h, k, ConstrualParams()).locations_of("a") for h in range(3)]
    assert paper == [("X",), ("X", "Y"), ("X", "Y", "Z")]
    authors = ConstrualParams.authors()
    assert [construe("direct", b, Facts(), h, k, authors).locations_of("a") for h in range(3)] \
        == [("X",), ("Y",), ("Z",)]
    facts = Facts().with_sighting("c", "X").with_failed_search("b", "Z")
    assert construe("direct", b, facts, 2, k, authors).to_dict() == {"a": ("Z",)}
    assert construe("direct", b, facts, 2, k, ConstrualParams()).to_dict() == {"a": ("X", "Y", "Z"), "c": ("X",)}


def test_similarity_upper_triangle_quirk():
    k = make_knowledge(np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), ITEMS, LOCS)  # a and b the same
    b = Beliefs.from_dict(ITEMS, LOCS, {"a": ["X"], "b": ["Y"]})
    paper = construe("similarity", b, Facts(), 0, k, ConstrualParams())
    assert paper.to_dict() == {"a": ("X", "Y"), "b": ("X", "Y")}
    quirk = ConstrualParams(similarity_upper_triangle=True)
    assert construe("similarity", b, Facts(), 0, k, quirk).to_dict() == {"a": ("X", "Y"), "b": ("Y",)}


def test_similarity_rounding_quirk():
    angle = np.arccos(1 - 0.8004)                      # distance 0.8004: 0.8 after rounding
    k = make_knowledge(np.array([[1.0, 0.0], [np.cos(angle), np.sin(angle)], [-1.0, 0.0]]), ITEMS, LOCS)
    b = Beliefs.from_dict(ITEMS, LOCS, {"b": ["Y"]})
    params = ConstrualParams(similarity_thresholds=(0.8,))
    assert construe("similarity", b, Facts(), 0, k, params).locations_of("a") == ()
    rounded = ConstrualParams(similarity_thresholds=(0.8,), similarity_decimals=3)
    assert construe("similarity", b, Facts(), 0, k, rounded).locations_of("a") == ("Y",)


def test_clustering_strict_join_quirk():
    k = make_knowledge(np.array([[1.0, 0.0], [2.0, 0.0], [0.0, 1.0]]), ITEMS, LOCS)  # a, b: distance 0
    b = Beliefs.from_dict(ITEMS, LOCS, {"a": ["X"], "b": ["X"]})
    assert len(location_centroids(b, k, 0.0)["X"]) == 1
    assert len(location_centroids(b, k, 0.0, strict_join=True)["X"]) == 2
    for params in (ConstrualParams(), ConstrualParams.authors()):      # predictions still at d <= t
        assert construe("clustering", b, Facts(), 0, k, params).items_at("X") == ("a", "b")


def test_clustering_keeps_beliefs_unless_the_authors_quirk():
    # Members at 0, 55, 80, 100, 110 degrees join one drifting centroid (threshold 0.5); the
    # centroid ends about 69 degrees from the first member, beyond the threshold.
    degrees = [0, 55, 80, 100, 110]
    items = tuple(f"i{d}" for d in degrees)
    rad = np.radians(degrees)
    k = make_knowledge(np.c_[np.cos(rad), np.sin(rad)], items, ("X",))
    b = Beliefs(items, ("X",), np.ones((5, 1), dtype=bool))
    assert len(location_centroids(b, k, 0.5)["X"]) == 1
    params = ConstrualParams(clustering_thresholds=(0.5,))
    assert construe("clustering", b, Facts(), 0, k, params).items_at("X") == items
    quirk = ConstrualParams(clustering_thresholds=(0.5,), clustering_keeps_beliefs=False)
    assert "i0" not in construe("clustering", b, Facts(), 0, k, quirk).items_at("X")


def test_levels_out_of_range_and_unknown_methods_are_clear_errors():
    k = make_knowledge(np.eye(3), ITEMS, LOCS)
    b = initial_beliefs(k)
    with pytest.raises(ValueError, match="level 3 is out of range"):
        construe("similarity", b, Facts(), 3, k, ConstrualParams())
    with pytest.raises(ValueError, match="'magic' is not a registered construal method \\(registered: none, direct, similarity, clustering"):
        construe("magic", b, Facts(), 0, k, ConstrualParams())


def test_params_from_config_carry_every_field():
    from harness.config import load_config
    from harness import PROJECT_ROOT

    assert ConstrualParams.from_config(load_config(PROJECT_ROOT / "configs" / "paper.yaml").construal) \
        == ConstrualParams.authors()
    from harness.config import ConstrualConfig, config_from_mapping
    assert ConstrualParams.from_config(ConstrualConfig()) == ConstrualParams()
    # a config unlike the defaults in every field: each configured value must arrive
    changed = {"similarity_thresholds": [0.25, 0.5], "clustering_thresholds": [0.3, 0.6, 0.9, 1.2],
               "direct_hops": [1, 2], "direct_uses_facts": False, "direct_cumulative": False,
               "similarity_upper_triangle": True, "similarity_decimals": 2, "clustering_strict_join": True,
               "clustering_keeps_beliefs": False}
    section = config_from_mapping({"construal": changed}).construal
    params = ConstrualParams.from_config(section)
    defaults = ConstrualParams()
    for f in dataclasses.fields(ConstrualConfig):
        assert f.name in changed, f"add {f.name} to this test"
        assert getattr(params, f.name) == getattr(section, f.name) != getattr(defaults, f.name), f.name
    params = ConstrualParams(similarity_thresholds=(0.5, 0.8), direct_hops=(0, 1, 2, 3))
    assert params.levels("similarity") == 2 and params.levels("direct") == 4 and params.levels("none") == 4


def reference_clustering(knowledge, beliefs, threshold, strict, keeps):
    """The paper's clustering written plainly with vectors, to check the fast one against."""
    def dist(a, b):
        return 1 - a @ b / np.linalg.norm(a) / np.linalg.norm(b)

    out = np.zeros(beliefs.matrix.shape, dtype=bool)
    for k in range(len(beliefs.locations)):
        sums, counts = [], []
        for i in np.flatnonzero(beliefs.matrix[:, k] & knowledge.has_vector):
            v = knowledge.vectors[i]
            d = [dist(v, s / c) for s, c in zip(sums, counts)]
            ok = [j for j, x in enumerate(d) if (x < threshold if strict else x <= threshold + 1e-9)]
            if ok:
                j = min(ok, key=lambda j: d[j])
                sums[j], counts[j] = sums[j] + v, counts[j] + 1
            else:
                sums.append(v.copy())
                counts.append(1)
        for i in np.flatnonzero(knowledge.has_vector):
            out[i, k] = any(dist(knowledge.vectors[i], s / c) <= threshold + 1e-9 for s, c in zip(sums, counts))
    return out | beliefs.matrix if keeps else out


@settings(max_examples=150, deadline=None)
@given(worlds(), thresholds, st.booleans(), st.booleans())
def test_clustering_matches_a_plain_reference(world, threshold, strict, keeps):
    knowledge, beliefs, _ = world
    params = ConstrualParams(clustering_thresholds=(threshold,), clustering_strict_join=strict,
                             clustering_keeps_beliefs=keeps)
    fast = construe("clustering", beliefs, Facts(), 0, knowledge, params)
    np.testing.assert_array_equal(fast.matrix, reference_clustering(knowledge, beliefs, threshold, strict, keeps))


@pytest.mark.parametrize("method", ["similarity", "clustering"])
def test_inference_starts_from_the_beliefs_revised_by_the_facts(method):
    # gate and door are close; gate was believed at X, then not found there and seen at Y
    vectors = np.array([[1.0, 0.0], [0.95, 0.3122]])          # cosine distance 0.05
    k = make_knowledge(vectors, ("gate", "door"), ("X", "Y"))
    b = Beliefs.from_dict(("gate", "door"), ("X", "Y"), {"gate": ["X"]})
    facts = Facts().with_failed_search("gate", "X").with_sighting("gate", "Y")
    params = ConstrualParams(similarity_thresholds=(0.5,), clustering_thresholds=(0.5,))
    out = construe(method, b, facts, 0, k, params)
    assert out.locations_of("door") == ("Y",)     # the sighting spreads; the disproved belief does not
    assert out.locations_of("gate") == ("Y",)


def test_a_centroid_whose_members_cancel_out_breaks_nothing():
    vectors = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    k = make_knowledge(vectors, ("a", "b", "c"), ("X",))
    b = Beliefs.from_dict(("a", "b", "c"), ("X",), {"a": ["X"], "b": ["X"]})
    params = ConstrualParams(clustering_thresholds=(2.0,), clustering_keeps_beliefs=False)
    with np.errstate(all="raise"):
        out = construe("clustering", b, Facts(), 0, k, params)
    # a and b (distance 2) join into a zero sum: a centroid with no direction, near nothing
    assert out.to_dict() == {}
