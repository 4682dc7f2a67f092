"""The paper's own examples (section 3 and Figure 2), with the cosine distances it quotes.

The vectors are built from a Gram matrix with exactly those distances and read through the
Numberbatch loader, so the vector, distance and construal code all take part."""

from __future__ import annotations

import numpy as np
import pytest

from harness.construal import Beliefs, ConstrualParams, Facts, construe
from harness.construal.clustering import location_centroids
from synthetic_vectors import knowledge_of, numberbatch_file

PAPER = {("door", "gate"): 0.422, ("door", "stairs"): 0.734,
         ("butter", "cake"): 0.648, ("bread", "cake"): 0.550, ("butter", "bread"): 0.498}
# Not quoted by the paper; chosen far apart so that only the quoted pairs can link items.
OTHER = {("gate", "stairs"): 0.9}
ITEMS = ("door", "gate", "stairs", "butter", "bread", "cake")
LOCATIONS = ("X", "Y", "Z")
# The paper's example thresholds: 0.5 (low construal level) and 0.8 (higher).
PARAMS = ConstrualParams(similarity_thresholds=(0.5, 0.8), clustering_thresholds=(0.5, 0.8))
LOW, HIGH = 0, 1


@pytest.fixture(scope="module")
def knowledge(tmp_path_factory):
    source = numberbatch_file(tmp_path_factory.mktemp("nb"), ITEMS, {**PAPER, **OTHER})
    return knowledge_of(source, ITEMS, LOCATIONS)


def beliefs(mapping):
    return Beliefs.from_dict(ITEMS, LOCATIONS, mapping)


def predict(method, knowledge, mapping, level):
    return construe(method, beliefs(mapping), Facts(), level, knowledge, PARAMS)


def test_the_vectors_give_the_quoted_distances(knowledge):
    index = {n: i for i, n in enumerate(ITEMS)}
    for (a, b), d in PAPER.items():
        assert knowledge.distances[index[a], index[b]] == pytest.approx(d, abs=1e-6)
    assert knowledge.vector_source == "word2vec:numberbatch-test.txt.gz"


# --------------------------------------------------------------------------- door, gate, stairs

def test_similarity_door_from_gate_low_from_stairs_only_higher(knowledge):
    # "A low level of abstraction may allow inference for the location of door from gate,
    # while a higher level of abstraction would be needed to infer location from stairs."
    known = {"gate": ["Y"], "stairs": ["Z"]}
    assert predict("similarity", knowledge, known, LOW).locations_of("door") == ("Y",)
    assert predict("similarity", knowledge, known, HIGH).locations_of("door") == ("Y", "Z")


def test_similarity_gate_at_x_from_door_at_low_level(knowledge):
    # door and stairs found at X; gate (0.422 from door) is inferred at X at threshold 0.5.
    known = {"door": ["X"], "stairs": ["X"]}
    assert predict("similarity", knowledge, known, LOW).locations_of("gate") == ("X",)


def test_clustering_door_and_stairs_separate_at_low_one_cluster_at_high(knowledge):
    known = beliefs({"door": ["X"], "stairs": ["X"]})
    door, stairs = knowledge.vector("door"), knowledge.vector("stairs")
    low = location_centroids(known, knowledge, 0.5)["X"]
    assert len(low) == 2                       # 0.734 > 0.5: each its own cluster
    np.testing.assert_allclose(low, [door, stairs], rtol=1e-6)
    high = location_centroids(known, knowledge, 0.8)["X"]
    assert len(high) == 1                      # 0.734 <= 0.8: one cluster, their mean
    np.testing.assert_allclose(high[0], (door + stairs) / 2, rtol=1e-6)


def cosine_distance(a, b):
    return 1 - a @ b / np.linalg.norm(a) / np.linalg.norm(b)


def test_clustering_door_and_gate_as_one_class_leave_stairs_out_at_high(knowledge):
    # door and gate (0.422 apart) at X form one class at 0.8. stairs is 0.734 from door, so
    # door alone would place it at X, but the class's centroid (door and gate's mean) lies
    # farther than 0.8 from stairs: clustering does not predict it, where similarity does.
    known = {"door": ["X"], "gate": ["X"]}
    assert [i for i in ITEMS if predict("clustering", knowledge, known, HIGH).locations_of(i)] == ["door", "gate"]
    assert predict("similarity", knowledge, known, HIGH).locations_of("stairs") == ("X",)
    (centroid,) = location_centroids(beliefs(known), knowledge, 0.8)["X"]     # why: one class, and
    assert cosine_distance(knowledge.vector("stairs"), centroid) > 0.8         # stairs beyond its reach


def test_clustering_gate_from_door_cluster_low_and_from_centroid_high(knowledge):
    known = {"door": ["X"], "stairs": ["X"]}
    assert predict("clustering", knowledge, known, LOW).locations_of("gate") == ("X",)
    # At 0.8 gate is compared with the centroid of door and stairs (the mean of their vectors),
    # which lies farther from gate than door does.
    centroid = location_centroids(beliefs(known), knowledge, 0.8)["X"][0]
    d = cosine_distance(knowledge.vector("gate"), centroid)
    assert 0.422 + 0.05 < d <= 0.8
    assert predict("clustering", knowledge, known, HIGH).locations_of("gate") == ("X",)


# --------------------------------------------------------------------------- butter, bread, cake

def test_similarity_only_butter_and_bread_share_a_class_at_low(knowledge):
    known = {"butter": ["Y"], "cake": ["Z"]}
    low = predict("similarity", knowledge, known, LOW)
    assert low.locations_of("bread") == ("Y",)           # butter 0.498 <= 0.5; cake 0.550 is not
    assert low.locations_of("butter") == ("Y",)          # cake is 0.648 away
    assert low.locations_of("cake") == ("Z",)
    high = predict("similarity", knowledge, known, HIGH)  # 0.8: one superclass of all three
    for item in ("bread", "butter", "cake"):
        assert high.locations_of(item) == ("Y", "Z")


def test_similarity_bread_needs_the_superclass_when_butter_is_unknown(knowledge):
    known = {"cake": ["Z"]}
    assert predict("similarity", knowledge, known, LOW).locations_of("bread") == ()
    assert predict("similarity", knowledge, known, HIGH).locations_of("bread") == ("Z",)


def test_clustering_classes_of_butter_bread_cake(knowledge):
    known = beliefs({"butter": ["X"], "bread": ["X"], "cake": ["X"]})
    butter, bread, cake = (knowledge.vector(n) for n in ("butter", "bread", "cake"))
    low = location_centroids(known, knowledge, 0.5)["X"]
    assert len(low) == 2                                  # {butter, bread} and {cake}
    np.testing.assert_allclose(low, [(butter + bread) / 2, cake], rtol=1e-6)
    high = location_centroids(known, knowledge, 0.8)["X"]
    np.testing.assert_allclose(high, [(butter + bread + cake) / 3], rtol=1e-6)


def test_clustering_bread_from_butter_low_and_from_cake_only_high(knowledge):
    assert predict("clustering", knowledge, {"butter": ["Y"]}, LOW).locations_of("bread") == ("Y",)
    assert predict("clustering", knowledge, {"cake": ["Z"]}, LOW).locations_of("bread") == ()
    assert predict("clustering", knowledge, {"cake": ["Z"]}, HIGH).locations_of("bread") == ("Z",)
    both = predict("clustering", knowledge, {"butter": ["Y"], "cake": ["Z"]}, HIGH)
    assert both.locations_of("bread") == ("Y", "Z")
