"""What a trial learns from plan runs: facts in both negative-fact modes, possession, and facts
overriding every construal."""

from __future__ import annotations

import numpy as np

from harness.agent.plan_run import PlanRunResult
from harness.agent.search import SearchResult
from harness.construal import Beliefs, ConstrualParams, Knowledge, construe
from harness.experiment.learning import TrialMemory

ITEMS = ("gate", "door", "stairs")
LOCATIONS = ("house", "farm")


def run(searches: list[SearchResult], sightings: list[tuple[str, str]]) -> PlanRunResult:
    failed = tuple((i, s.location) for s in searches for i in s.not_found)
    return PlanRunResult(
        success=all(s.success for s in searches), route=tuple(s.location for s in searches),
        searches=tuple(searches), sightings=tuple(sorted(sightings)), failed_searches=failed, start=(0.0, 0.0),
        end=(1.0, 1.0), end_reason="exited", ticks=10, distance_cm=0, path_blocks=0.0, steps=10, wall_s=0.0,
        server_s=0.0, motion="teleport", route_mode="listed")


def search(location, found=(), not_found=(), missed=()) -> SearchResult:
    return SearchResult(location, tuple(found), tuple(not_found), ("entrance",), 5, "pattern_done", tuple(missed))


def memory(mode: str, kinds=lambda i: (i,), possession: bool = True) -> TrialMemory:
    return TrialMemory(mode, kinds, keeps_possession=possession)


def test_search_mode_the_latest_fact_wins():
    m = memory("search")
    m.learn(run([search("house", not_found=["gate"])], [("door", "house")]))
    assert ("gate", "house") in m.facts.failed_searches and ("door", "house") in m.facts.sightings
    m.learn(run([search("farm", found=["door"])], [("door", "farm"), ("gate", "house")]))
    assert ("gate", "house") in m.facts.sightings and ("gate", "house") not in m.facts.failed_searches
    m.learn(run([search("house", not_found=["door"])], []))
    assert ("door", "house") in m.facts.failed_searches
    assert m.possession == {"door"}
    assert len(m.sightings) == 3               # every pair ever seen counts as an observation


def test_observation_mode_a_missed_then_found_item_is_struck_off():
    m = memory("observation", possession=False)
    m.learn(run([search("house", found=["gate"], missed=["gate"])], [("gate", "house"), ("door", "farm")]))
    assert ("gate", "house") in m.facts.failed_searches
    assert ("gate", "house") not in m.facts.sightings and ("door", "farm") in m.facts.sightings
    # seen there before: a later miss there is not recorded (the authors' "not sLoc in xObserve")
    m.learn(run([search("farm", not_found=["door"], missed=["door"])], []))
    assert ("door", "farm") not in m.facts.failed_searches
    assert m.possession == set()


def test_a_failed_search_by_type_strikes_off_every_row_of_the_type():
    kinds = {"gate": ("gate", "door"), "door": ("gate", "door"), "stairs": ("stairs",)}
    m = memory("search", kinds=kinds.__getitem__)
    m.learn(run([search("farm", not_found=["gate"])], []))
    assert m.facts.failed_searches == {("gate", "farm"), ("door", "farm")}


def knowledge(level0: dict[str, list[str]]) -> Knowledge:
    vectors = np.array([[1.0, 0.0], [0.9, 0.1], [0.0, 1.0]])
    dist = 1 - (vectors @ vectors.T) / np.outer(np.linalg.norm(vectors, axis=1), np.linalg.norm(vectors, axis=1))
    b = Beliefs.from_dict(ITEMS, LOCATIONS, level0)
    return Knowledge(ITEMS, LOCATIONS, {0: b, 1: b, 2: b}, dist, vectors, "hand-made", ())


def test_learned_facts_override_every_construal():
    k = knowledge({"door": ["house"], "gate": ["farm"]})
    m = memory("search")
    m.learn(run([search("house", not_found=["gate"])], [("stairs", "farm")]))
    m.learn(run([search("farm", not_found=["gate"])], []))
    params = ConstrualParams(similarity_thresholds=(0.5, 0.8, 1.0), clustering_thresholds=(0.5, 0.8, 1.0))
    for method in ("none", "direct", "similarity", "clustering"):
        for level in range(3):
            p = construe(method, k.direct_level(0), m.facts, level, k, params)
            # gate would inherit the house from door (distance 0.006) and keeps its own farm,
            # but both searches failed
            assert p.locations_of("gate") == (), (method, level)
            assert "farm" in p.locations_of("stairs"), (method, level)
