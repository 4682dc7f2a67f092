"""The construal's holders on their own: levels per method, beliefs compared and combined only over
the same axes, knowledge frozen and checked, and errors that name what is wrong."""

from __future__ import annotations

import numpy as np
import pytest

from harness.construal import Beliefs, ConstrualParams, Knowledge, construe
from harness.construal.beliefs import Facts
from harness.construal.knowledge import MissingVectorError
from harness.construal.params import level_value

ITEMS = ("gate", "door", "stairs")
LOCATIONS = ("house", "farm")


def beliefs(mapping=None, items=ITEMS, locations=LOCATIONS) -> Beliefs:
    return Beliefs.from_dict(items, locations, mapping or {})


def knowledge(**kw) -> Knowledge:
    vectors = np.array([[1.0, 0.0], [0.9, 0.1], [0.0, 1.0]])
    b = beliefs({"door": ["house"]})
    args = dict(items=list(ITEMS), locations=list(LOCATIONS), direct_levels={0: b, 1: b, 2: b},
                distances=np.zeros((3, 3)), vectors=vectors, vector_source="hand-made")
    args.update(kw)
    return Knowledge(**args)


def test_each_method_has_as_many_levels_as_its_own_values():
    p = ConstrualParams(direct_hops=(0, 1), similarity_thresholds=(0.0, 0.5, 0.8), clustering_thresholds=(0.1,) * 4)
    assert [p.levels(m) for m in ("direct", "similarity", "clustering", "none")] == [2, 3, 4, 4]
    q = ConstrualParams(direct_hops=(0,), similarity_thresholds=(0.0, 0.5, 0.8, 0.9, 1.0), clustering_thresholds=(0.1,))
    assert q.levels("none") == 5 and q.levels("clustering") == 1 and q.levels("direct") == 1


def test_a_level_out_of_range_names_the_levels_there_are():
    assert level_value((0.0, 0.8, 1.0), 2, "similarity thresholds") == 1.0
    with pytest.raises(ValueError, match=r"^similarity thresholds: level 3 is out of range; this configuration "
                                         r"has levels 0\.\.2 \(0\.0, 0\.8, 1\.0\)$"):
        level_value((0.0, 0.8, 1.0), 3, "similarity thresholds")
    with pytest.raises(ValueError, match=r"direct retrieval hops: level -1"):
        level_value((0, 1, 2), -1, "direct retrieval hops")


def test_beliefs_are_equal_only_over_the_same_items_and_locations():
    a = beliefs({"gate": ["house"]})
    assert a == beliefs({"gate": ["house"]}) and hash(a) == hash(beliefs({"gate": ["house"]}))
    assert a != beliefs({"gate": ["farm"]})
    other_locations = beliefs({}, locations=("house", "lake"))
    other_items = beliefs({}, items=("gate", "door", "boat"))
    assert not beliefs({}).same_axes(other_locations) and not beliefs({}).same_axes(other_items)
    assert beliefs({}) != other_locations and beliefs({}) != other_items      # empty matrices alike, axes not
    for other in (other_locations, other_items):
        with pytest.raises(ValueError, match="^beliefs over different items or locations cannot be combined$"):
            a.union(other)
    assert repr(beliefs({"gate": ["house", "farm"], "door": ["farm"]})) == "Beliefs(3 items x 2 locations, 3 pairs)"
    empty = Beliefs.empty(ITEMS, LOCATIONS)
    assert empty.matrix.dtype == bool and empty == beliefs({})


def test_unknown_items_and_locations_are_named():
    b = beliefs({})
    with pytest.raises(KeyError, match=r"'boat' is not an item of these beliefs"):
        b.item_index("boat")
    with pytest.raises(KeyError, match=r"location 'lake' is not on this map: house, farm"):
        b.location_index("lake")
    with pytest.raises(KeyError, match=r"location 'lake' \(for 'gate'\) is not on this map: house, farm"):
        Beliefs.from_dict(ITEMS, LOCATIONS, {"gate": ["lake"]})


def test_knowledge_is_frozen_and_kept_apart_from_what_it_was_built_from():
    vectors = np.array([[1.0, 0.0], [0.9, 0.1], [0.0, 1.0]])
    distances = np.zeros((3, 3), dtype=int)
    k = knowledge(vectors=vectors, distances=distances)
    vectors[0, 0] = 5.0
    distances[0, 1] = 7
    assert k.vectors[0, 0] == 1.0 and k.distances[0, 1] == 0.0 and k.distances.dtype == float
    for a in (k.vectors, k.distances):
        with pytest.raises(ValueError):
            a[0, 0] = 2.0
    assert k.items == ITEMS and k.locations == LOCATIONS and isinstance(k.missing_vectors, tuple)
    with pytest.raises(TypeError):
        k.direct_levels[3] = beliefs({})


def test_knowledge_refuses_levels_and_matrices_over_other_axes():
    with pytest.raises(ValueError, match="^direct level 1 is over other items or locations than the knowledge$"):
        knowledge(direct_levels={0: beliefs({}), 1: beliefs({}, locations=("house", "lake"))})
    with pytest.raises(ValueError, match=r"^distance matrix has shape \(2, 2\), expected \(3, 3\)$"):
        knowledge(distances=np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"^vector matrix has shape \(2, 2\), expected \(3, dim\)$"):
        knowledge(vectors=np.ones((2, 2)))
    with pytest.raises(ValueError, match=r"^vector matrix has shape \(3,\), expected \(3, dim\)$"):
        knowledge(vectors=np.ones(3))
    with pytest.raises(ValueError, match="^missing_vectors must list exactly the items whose vector rows are NaN$"):
        knowledge(vectors=np.array([[1.0, 0.0], [np.nan, np.nan], [0.0, 1.0]]))
    k = knowledge(vectors=np.array([[1.0, 0.0], [np.nan, np.nan], [0.0, 1.0]]), missing_vectors=["door"])
    with pytest.raises(MissingVectorError) as err:
        k.vector("door")
    assert str(err.value) == "'door' has no vector in hand-made" and err.value.args == ("door",)
    with pytest.raises(KeyError, match=r"no direct retrieval level for 5 RelatedTo hop\(s\); known: 0, 1, 2"):
        k.direct_level(5)


@pytest.mark.parametrize("method", ["none", "direct", "similarity", "clustering"])
def test_construal_refuses_beliefs_over_other_locations(method):
    k = knowledge()
    params = ConstrualParams()
    with pytest.raises(ValueError, match=r"^the beliefs are over other items or locations than the knowledge "
                                         r"\(3 x 2 vs 3 x 2\)$"):
        construe(method, beliefs({}, locations=("farm", "house")), Facts(), 0, k, params)


def orthogonal_groups():
    from harness.construal.knowledge import VectorGroups

    vectors = np.array([[1.0, 0.0], [0.0, 1.0]])
    gram = vectors @ vectors.T
    return VectorGroups(np.array([0, 1]), vectors, gram, np.sqrt(np.diag(gram)))


def test_a_vector_at_the_threshold_joins_the_centroid_unless_the_join_is_strict():
    from harness.construal.clustering import cluster

    groups = orthogonal_groups()                  # cosine distance 1 between the two
    members = np.array([0, 1])
    assert list(cluster(groups, members, 1.0).assignment) == [0, 0]
    assert list(cluster(groups, members, 1.0, strict_join=True).assignment) == [0, 1]
    # within the floating-point slack below the threshold it still joins (and only unless strict)
    assert list(cluster(groups, members, 1.0 - 1e-12).assignment) == [0, 0]
    assert list(cluster(groups, members, 1.0 - 1e-12, strict_join=True).assignment) == [0, 1]
    assert list(cluster(groups, members, 0.99).assignment) == [0, 1]


def test_facts_are_frozen_sets_and_a_pair_is_never_both_seen_and_not_found():
    facts = Facts([("gate", "house")], {("door", "farm")})
    assert facts.sightings == frozenset({("gate", "house")}) and isinstance(facts.sightings, frozenset)
    assert facts.failed_searches == frozenset({("door", "farm")}) and isinstance(facts.failed_searches, frozenset)
    with pytest.raises(ValueError, match=r"^a pair cannot be both seen and not found: \[\('gate', 'house'\)\]$"):
        Facts({("gate", "house")}, {("gate", "house")})
    k = knowledge(vectors=np.array([[1.0, 0.0], [np.nan, np.nan], [0.0, 1.0]]), missing_vectors=["door"])
    assert k.missing_vectors == ("door",)


def test_clustering_joins_strictly_only_when_configured():
    # gate and stairs are orthogonal, both believed at the house; door points away from gate. Joined
    # (distance 1 <= 1) they make one centroid between them, which door is farther than 1 from; kept
    # apart (strict: 1 < 1 fails), stairs' own centroid is within 1 of door.
    vectors = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    k = knowledge(vectors=vectors)
    believed = beliefs({"gate": ["house"], "stairs": ["house"]})
    joined = construe("clustering", believed, Facts(), 0, k, ConstrualParams(clustering_thresholds=(1.0,)))
    strict = construe("clustering", believed, Facts(), 0, k,
                      ConstrualParams(clustering_thresholds=(1.0,), clustering_strict_join=True))
    assert "house" not in joined.locations_of("door")
    assert "house" in strict.locations_of("door")
