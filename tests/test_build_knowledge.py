"""The Knowledge of a map under the default configuration: authors' levels, GloVe vectors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from harness.config import Config, ConfigError, with_overrides
from harness.construal import ConstrualParams, Facts, construe, initial_beliefs
from harness.knowledge import build
from harness.knowledge.build import build_knowledge
from harness.knowledge.vectors import VectorSourceError

NO_GLOVE = ("minecart with chest", "minecart with command block", "minecart with furnace",
            "minecart with hopper", "minecart", "monster spawner", "minecart with tnt")


@pytest.fixture(scope="module")
def cfg(tmp_path_factory):
    return with_overrides(Config(), knowledge={"vectors_cache": tmp_path_factory.mktemp("vectors")})


@pytest.fixture(scope="module")
def high(world, cfg, glove):
    return build_knowledge(world, "high", cfg)


def test_knowledge_of_the_high_map(world, high):
    assert high.items == tuple(world.items) and len(high.items) == 746
    assert high.locations == tuple(loc.name for loc in world.town.locations("high")) and len(high.locations) == 18
    assert high.vector_source == "glove-6B-50d (stand-in)"
    assert sorted(high.missing_vectors) == sorted(NO_GLOVE)
    assert high.distances.shape == (746, 746) and high.vectors.shape == (746, 50)
    i, j = world.items["acacia boat"].index, world.items["birch boat"].index
    assert high.distances[i, j] == pytest.approx(0.0, abs=1e-6)        # both /c/en/boat
    m = world.items["minecart"].index
    assert np.isnan(high.distances[m]).all()
    assert initial_beliefs(high).locations_of("acacia boat") == ("lake",)


def test_every_method_runs_on_the_real_knowledge(high):
    beliefs = initial_beliefs(high)
    facts = Facts().with_sighting("cake", "kitchen").with_failed_search("acacia boat", "lake")
    for method in ("none", "direct", "similarity", "clustering"):
        for level in range(3):
            out = construe(method, beliefs, facts, level, high, ConstrualParams())
            assert ("cake", "kitchen") in out.pairs() and ("acacia boat", "lake") not in out.pairs()


def test_a_second_build_reads_the_distance_cache(world, cfg, high, monkeypatch):
    def no_source(*args, **kwargs):
        raise AssertionError("the vector source was loaded although the cache holds the distances")

    monkeypatch.setattr(build, "load_source", no_source)
    again = build_knowledge(world, "low", cfg)
    np.testing.assert_array_equal(again.distances, high.distances)
    assert len(again.locations) == 6


def test_numberbatch_without_a_path_is_a_clear_error(world, cfg):
    with pytest.raises(ConfigError, match=r"knowledge\.vectors_path: must name .*clt data fetch numberbatch"):
        with_overrides(cfg, knowledge={"vectors": "numberbatch"})
    # a Config assembled in code skips the loader's checks; building its knowledge still refuses
    nb = dataclasses.replace(cfg, knowledge=dataclasses.replace(cfg.knowledge, vectors="numberbatch"))
    with pytest.raises(VectorSourceError, match="vectors_path is not set .*clt data fetch numberbatch"):
        build_knowledge(world, "low", nb)


def test_normalised_concepts_use_the_vector_vocabulary(world, cfg, glove):
    concepts = build.item_concepts(world, with_overrides(cfg, knowledge={"concepts": "normalised"}), glove)
    by_name = dict(zip(world.items, concepts))
    assert by_name["acacia boat"] == "/c/en/boat"            # GloVe has no phrases: trimmed to a word
    assert by_name["minecart"] == "/c/en/minecart"           # unknown and untrimmable: kept, no vector
    assert by_name["oak sign"] == "/c/en/sign"               # type "sign"


def test_numberbatch_from_a_path(world, cfg, tmp_path):
    from synthetic_vectors import write_word2vec

    path = write_word2vec(tmp_path / "numberbatch-en-19.08.txt.gz",
                          {"boat": np.array([1.0, 0.0]), "door": np.array([0.0, 1.0]), "gate": np.array([1.0, 1.0])})
    nb = with_overrides(cfg, knowledge={"vectors": "numberbatch", "vectors_path": path})
    knowledge = build_knowledge(world, "low", nb)
    assert knowledge.vector_source == "numberbatch-en-19.08"
    i, j = world.items["acacia door"].index, world.items["acacia fence gate"].index
    assert knowledge.distances[i, j] == pytest.approx(1 - 2 ** -0.5)
    assert "acacia boat" not in knowledge.missing_vectors and "anvil" in knowledge.missing_vectors
