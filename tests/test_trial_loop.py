"""The trial loop's own decisions, with every part but the game real: construal, planning, learning
and the row run as in a sweep, while each plan run is answered by a scripted game that says which
(item, location) pairs are there. What is checked: when a trial succeeds, what is in possession
under each expansion, and how the identification mode reaches what a failed search strikes off."""

from __future__ import annotations

import dataclasses
import typing

import numpy as np
import pytest

from harness.agent.plan_run import PlanRunResult
from harness.agent.search import SearchResult
from harness.agent.sightings import IDENTIFICATIONS
from harness.config import AgentConfig, config_from_mapping, config_hash
from harness.construal import Beliefs, ConstrualParams, Knowledge
from harness.experiment import trial as trial_module
from harness.experiment.trial import KINDS_BY_IDENTIFICATION, MapContext, TrialSpec, run_trial, same_kind
from harness.planning import Recipes

LOCATIONS = ("house", "farm", "lake")


class ScriptedGame:
    """Stands in for the plan runs: a search finds what ``there`` holds at its location, and a
    run stops at its first location where something was not found (as :func:`run_plan` does)."""

    def __init__(self, there: set[tuple[str, str]]):
        self.there = there
        self.plans: list[tuple[tuple[str, tuple[str, ...]], ...]] = []

    def __call__(self, ctx, spec, client, plan, position, number, keep_path) -> PlanRunResult:
        self.plans.append(plan.visits)
        searches = []
        for location, items in plan.visits:
            found = tuple(i for i in items if (i, location) in self.there)
            missing = tuple(i for i in items if i not in found)
            searches.append(SearchResult(location, found, missing, ("entrance",), 10,
                                         "all_found" if not missing else "pattern_done", missed_on_arrival=missing))
            if missing:
                break
        seen = tuple(sorted((i, s.location) for s in searches for i in s.found))
        return PlanRunResult(
            success=all(s.success for s in searches) and len(searches) == len(plan.visits),
            route=tuple(s.location for s in searches), searches=tuple(searches), sightings=seen,
            failed_searches=tuple((i, s.location) for s in searches for i in s.not_found),
            start=position, end=(float(number), 0.0), end_reason="exited", ticks=100, distance_cm=10,
            path_blocks=1.0, steps=100, wall_s=0.0, server_s=0.0, motion="teleport", route_mode="listed")


def context(world, items: tuple[str, ...], believed: dict[str, list[str]], recipes: dict[str, list[str]],
            **sections) -> MapContext:
    """A map context over hand-made knowledge of real items (their Malmo types are the world's)."""
    cfg = config_from_mapping(sections)
    b = Beliefs.from_dict(items, LOCATIONS, believed)
    vectors = np.eye(len(items))
    knowledge = Knowledge(items, LOCATIONS, {0: b, 1: b, 2: b}, 1.0 - vectors, vectors, "hand-made", ())
    return MapContext(cfg, world, "low", knowledge, Recipes.from_mapping(recipes, items), None,
                      ConstrualParams.from_config(cfg.construal), config_hash(cfg))


def play(monkeypatch, ctx: MapContext, game: ScriptedGame, task: str, construal: str = "none"):
    monkeypatch.setattr(trial_module, "_run", game)
    return run_trial(ctx, TrialSpec(task, construal, "low", 0), client=None).row


def test_a_run_that_finds_only_some_of_its_items_is_not_a_success(world, monkeypatch):
    # the boat is believed nowhere: the one plan sends its ingredients, planks to the house and a
    # wooden shovel to the farm; only the planks are there
    items = ("dark oak boat", "dark oak wood planks", "wooden shovel")
    ctx = context(world, items, {"dark oak wood planks": ["house"], "wooden shovel": ["farm"]},
                  {"dark oak boat": ["dark oak wood planks", "wooden shovel"]}, trial={"max_plans": 3})
    game = ScriptedGame({("dark oak wood planks", "house")})
    row = play(monkeypatch, ctx, game, "dark oak boat")
    first = row.runs[0]
    assert first.found == ("dark oak wood planks",) and first.not_found == ("wooden shovel",)
    assert first.outcome == "failure"
    assert row.result == "failure" and row.plan_runs == 3       # the trial went on re-planning
    assert row.planning_sessions == 3 and row.no_plan_runs == 2     # the shovel is believed nowhere else
    assert [r.no_plan for r in row.runs] == [False, True, True]


def test_a_run_that_finds_every_item_ends_the_trial_as_a_success(world, monkeypatch):
    items = ("dark oak boat", "dark oak wood planks", "wooden shovel")
    ctx = context(world, items, {"dark oak wood planks": ["house"], "wooden shovel": ["farm"]},
                  {"dark oak boat": ["dark oak wood planks", "wooden shovel"]}, trial={"max_plans": 3})
    game = ScriptedGame({("dark oak wood planks", "house"), ("wooden shovel", "farm")})
    row = play(monkeypatch, ctx, game, "dark oak boat")
    assert row.result == "success" and row.plan_runs == 1 and row.runs[0].outcome == "success"


@pytest.fixture()
def memories(monkeypatch) -> list:
    """Every TrialMemory the trial loop makes, as it made it."""
    made = []
    real = trial_module.TrialMemory

    def recording(*args, **kwargs):
        made.append(real(*args, **kwargs))
        return made[-1]

    monkeypatch.setattr(trial_module, "TrialMemory", recording)
    return made


BOAT = ("dark oak boat", "dark oak wood planks", "wooden shovel")
BOAT_RECIPE = {"dark oak boat": ["dark oak wood planks", "wooden shovel"]}


def test_items_found_by_a_failed_run_are_in_possession_under_the_papers_expansion(world, monkeypatch, memories):
    # run 1 finds the planks at the house but no shovel at the farm; the shovel is also believed at
    # the lake, where it is. With the planks in possession the next plan seeks the shovel alone.
    ctx = context(world, BOAT, {"dark oak wood planks": ["house"], "wooden shovel": ["farm", "lake"]}, BOAT_RECIPE,
                  trial={"max_plans": 4, "expansion": "paper"})
    game = ScriptedGame({("dark oak wood planks", "house"), ("wooden shovel", "lake")})
    row = play(monkeypatch, ctx, game, "dark oak boat")
    assert [r.sought for r in row.runs] == [(("house", ("dark oak wood planks",)), ("farm", ("wooden shovel",))),
                                            (("lake", ("wooden shovel",)),)]
    assert row.result == "success"
    assert memories[0].possession == {"dark oak wood planks", "wooden shovel"}


def test_the_authors_expansion_keeps_nothing_in_possession(world, monkeypatch, memories):
    ctx = context(world, BOAT, {"dark oak boat": ["lake"], "dark oak wood planks": ["house"]}, BOAT_RECIPE,
                  trial={"max_plans": 2, "expansion": "authors"})
    row = play(monkeypatch, ctx, ScriptedGame({("dark oak wood planks", "house"), ("dark oak boat", "farm")}),
               "dark oak boat")
    assert row.expansion == "authors" and row.runs[-1].found == ("dark oak boat",)
    assert not memories[0].keeps_possession and memories[0].possession == set()


@pytest.mark.parametrize("identification", ["narrowed", "type"])
def test_the_identification_mode_decides_what_a_failed_search_strikes_off(world, monkeypatch, identification):
    # Orange wool (the task) is made of white wool and orange dye here, and both wools are believed at
    # the house. Run 1 seeks the orange wool at the house and fails. Identified by type, that failed
    # search counts for every wool there, so the white wool is struck off too and no plan is left
    # (the next run is a no-plan run); narrowed, the next plan seeks the white wool at the house.
    items = (*world.items.names_of_type("wool"), "orange dye")      # a failed search may name any wool
    ctx = context(world, items, {"orange wool": ["house"], "white wool": ["house"], "orange dye": ["farm"]},
                  {"orange wool": ["white wool", "orange dye"]},
                  trial={"max_plans": 2}, agent={"identification": identification})
    game = ScriptedGame(set())
    row = play(monkeypatch, ctx, game, "orange wool")
    assert row.identification == identification
    first, second = row.runs
    assert first.sought == (("house", ("orange wool",)),) and not first.no_plan
    if identification == "type":
        assert second.no_plan and second.sought[0][1] == ("orange wool",)
        assert (second.score, second.level, second.depth) == (None, None, None)
        assert row.no_plan_runs == 1 and row.planning_sessions == 2
    else:
        assert not second.no_plan
        assert ("house", ("white wool",)) in second.sought


def test_every_identification_mode_has_its_kinds_and_an_unknown_one_is_refused(world):
    modes = set(typing.get_args(typing.get_type_hints(AgentConfig)["identification"]))
    assert set(KINDS_BY_IDENTIFICATION) == modes == set(IDENTIFICATIONS)
    assert tuple(same_kind(world, "narrowed")("orange wool")) == ("orange wool",)
    by_type = same_kind(world, "type")("orange wool")
    assert "white wool" in by_type and "orange wool" in by_type
    assert set(by_type) == set(world.items.names_of_type("wool"))
    with pytest.raises(ValueError, match=r"identification 'tpye' is not one of narrowed, type"):
        same_kind(world, "tpye")


def test_the_papers_config_identifies_by_type_in_the_trial_loop(world, monkeypatch, memories):
    from harness import PROJECT_ROOT
    from harness.config import load_config

    paper = load_config(PROJECT_ROOT / "configs" / "paper.yaml")
    assert paper.agent.identification == "type"
    items = (*world.items.names_of_type("wool"), "orange dye")
    ctx = context(world, items, {"orange wool": ["house"]}, {}, **{
        k: dataclasses.asdict(getattr(paper, k)) for k in ("trial", "agent")})
    play(monkeypatch, ctx, ScriptedGame(set()), "orange wool")
    (memory,) = memories
    assert set(memory.same_kind("orange wool")) == set(world.items.names_of_type("wool"))


def test_the_row_adds_up_its_runs_and_names_its_condition(world, monkeypatch):
    from harness.experiment.row import WALL_CLOCK_FIELDS, comparable

    ctx = context(world, BOAT, {"dark oak wood planks": ["house"], "wooden shovel": ["farm", "lake"]}, BOAT_RECIPE,
                  name="loop", trial={"max_plans": 4, "plans_per_replan": 2},
                  agent={"motion": "teleport", "route": "shortest", "negative_facts": "observation"})
    game = ScriptedGame({("dark oak wood planks", "house"), ("wooden shovel", "lake")})
    row = play(monkeypatch, ctx, game, "dark oak boat", construal="similarity")
    assert row.trial_id == f"{ctx.config_hash[:12]}/dark oak boat/similarity/low/0"
    assert (row.task, row.construal, row.map, row.seed, row.condition) == ("dark oak boat", "similarity", "low", 0,
                                                                           "loop")
    assert (row.plans_per_replan, row.motion, row.route, row.negative_facts, row.backend) == (
        2, "teleport", "shortest", "observation", "mock")
    assert row.config_hash == ctx.config_hash and row.vector_source == "hand-made"
    assert row.result == "success" and row.plan_runs == len(row.runs) == 2 and row.planning_sessions == 1
    assert row.ticks == 200 and row.distance_cm == 20 and row.no_plan_runs == 0 and row.capped_depths == 0
    assert row.observations == 2                       # the planks at the house, the shovel at the lake
    assert row.last_plan == row.runs[-1].sought == (("house", ("dark oak wood planks",)), ("lake", ("wooden shovel",)))
    first, second = row.runs
    assert (first.index, second.index) == (1, 2) and not first.no_plan
    assert first.level == 0 and first.depth == 1 and first.score == game_score(ctx, first)
    assert first.locations == ("house", "farm") and first.end_reason == "exited" and first.path_blocks == 1.0
    assert first.start == (float(first.start[0]), float(first.start[1])) and first.end == (1.0, 0.0)
    assert second.start == first.end and second.end == (2.0, 0.0)
    assert second.outcome == "success" and second.not_found == ()
    plain = row.to_dict()
    assert plain["last_plan"] == [["house", ["dark oak wood planks"]], ["lake", ["wooden shovel"]]]
    assert set(plain) - set(comparable(plain)) == set(WALL_CLOCK_FIELDS)


def game_score(ctx, entry, method: str = "similarity") -> float:
    """The score the planner gave the plan the entry ran, recomputed from the method's level values."""
    from harness.experiment.trial import level_values, planner_settings

    settings = planner_settings(ctx.cfg, method, len(ctx.knowledge.locations), ctx.params)
    return settings.score.__call__(len(entry.sought), entry.depth, entry.level,
                                   level_values(method, ctx.params)[entry.level])


def test_direct_retrieval_scores_by_its_hops_and_capped_depths_are_counted(world, monkeypatch):
    ctx = context(world, BOAT, {"dark oak wood planks": ["house"], "wooden shovel": ["farm", "lake"]}, BOAT_RECIPE,
                  trial={"max_plans": 2, "scoring": "authors", "plan_cap": 1},
                  construal={"direct_hops": [0, 1], "similarity_thresholds": [0.0, 0.5, 0.8, 1.0]})
    game = ScriptedGame({("dark oak wood planks", "house"), ("wooden shovel", "lake")})
    row = play(monkeypatch, ctx, game, "dark oak boat", construal="direct")
    first = row.runs[0]
    assert first.score == game_score(ctx, first, "direct")
    assert {first.level for first in row.runs} <= {0, 1}
    # each level's depth 1 has two plans (the shovel at the farm or the lake) and the cap keeps one
    assert row.capped_depths >= 2


def test_each_method_reads_its_own_level_values_and_settings():
    from harness.experiment.trial import level_values, planner_settings
    from harness.planning import ScoreRule

    params = ConstrualParams(direct_hops=(0, 2), similarity_thresholds=(0.1, 0.5, 0.9),
                             clustering_thresholds=(0.2, 0.4, 0.6, 0.8))
    assert level_values("direct", params) == (0.0, 2.0)
    assert level_values("similarity", params) == (0.1, 0.5, 0.9)
    assert level_values("clustering", params) == (0.2, 0.4, 0.6, 0.8)
    assert level_values("none", params) == (0.1, 0.5, 0.9)
    cfg = config_from_mapping({"trial": {"scoring": "authors", "location_weight": 0.5, "abstraction_weight": 2.0,
                                         "make_penalty": False, "plans_per_replan": 3, "expansion": "authors",
                                         "max_expansions": 2, "plan_cap": 50}})
    s = planner_settings(cfg, "clustering", 7, params)
    assert s.score == ScoreRule("authors", 7, 4, 0.5, 2.0, False)
    assert (s.expansion, s.max_expansions, s.plan_cap, s.keep_top) == ("authors", 2, 50, 3)


def test_no_more_runs_than_max_plans_even_in_the_middle_of_a_session(world, monkeypatch):
    ctx = context(world, BOAT, {"dark oak boat": ["house", "farm", "lake"]}, {},
                  trial={"max_plans": 3, "plans_per_replan": 2})
    row = play(monkeypatch, ctx, ScriptedGame(set()), "dark oak boat")
    assert row.plan_runs == 3 and row.planning_sessions == 2 and row.result == "failure"


class Narrator:
    """What a TrialObserver hears."""

    def __init__(self):
        self.heard = []

    def planned(self, number, session, chosen):
        self.heard.append(("planned", number, session is None, [p.visits for p in chosen]))

    def ran(self, entry, result):
        self.heard.append(("ran", entry.index, result.end))


def test_the_observer_hears_each_session_and_each_run_in_order(world, monkeypatch):
    ctx = context(world, BOAT, {"dark oak boat": ["house"]}, {}, trial={"max_plans": 2})
    monkeypatch.setattr(trial_module, "_run", ScriptedGame(set()))
    narrator = Narrator()
    outcome = run_trial(ctx, TrialSpec("dark oak boat", "none", "low", 0), client=None, observer=narrator)
    (_, _, _, no_plan_visits) = narrator.heard[2]
    assert narrator.heard[:2] == [("planned", 1, False, [(("house", ("dark oak boat",)),)]), ("ran", 1, (1.0, 0.0))]
    assert narrator.heard[2][:3] == ("planned", 2, True) and no_plan_visits[0][0][1] == ("dark oak boat",)
    assert narrator.heard[3] == ("ran", 2, (2.0, 0.0))
    assert [r.end for r in outcome.results] == [(1.0, 0.0), (2.0, 0.0)]
    row = outcome.row
    assert row.start_time <= row.end_time and row.start_time.endswith("+00:00")
    assert 0.0 <= row.plan_time_s and 0.0 <= row.run_time_s
    assert row.plan_time_s + row.run_time_s <= row.total_time_s + 1e-3
    from harness import __version__

    assert row.scoring == "paper" and row.code_version.startswith(__version__)
