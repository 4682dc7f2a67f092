"""Under ``expansion: authors`` the planner runs the plans the authors' own ``plan()``/``review()``
would, ties included: checked against their procedure re-derived plainly (tests/authors_plan.py)
on random states of a small world with a five-depth recipe chain, on hand-made states for each
way ties can break differently, and on the paper's tasks and maps."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import settings as settings_
from hypothesis import strategies as st

from authors_plan import as_column, their_plans, their_ranking, their_session
from harness.config import load_config
from harness.construal import Beliefs, construe, initial_beliefs
from harness.construal.beliefs import Facts
from harness.experiment.trial import MapContext, level_values, planner_settings
from harness.planning import Level, PlannerSettings, Recipes, ScoreRule, plan_session
from harness import PROJECT_ROOT

ITEMS = ("boat", "planks", "stick", "log", "sapling", "seed", "rope")
LOCATIONS = ("dock", "forest", "mill", "shed")          # the map's order
LISTED = ("mill", "shed", "dock", "forest")             # their set*_pLoc order
RECIPES = Recipes.from_mapping({"boat": ["planks", "stick"], "planks": ["log"], "stick": ["planks"],
                                "log": ["sapling"], "sapling": ["seed"]}, ITEMS)
# boat; planks, stick; planks, log; log, sapling; sapling, seed (then seed: past depth 4)
CYCLIC = Recipes.from_mapping({"boat": ["planks", "rope"], "planks": ["log"], "log": ["planks"]}, ITEMS)
# boat; planks, rope; log, rope; planks, rope; log, rope: depths 1 and 3, 2 and 4 need the same items
VALUES = (0.0, 0.8, 1.0)


def ours(levels, settings, seed, recipes=RECIPES):
    s = plan_session(levels, "boat", recipes, frozenset(), settings, seed)
    return [as_column(p.visits, p.score, LISTED) for p in s.ranked]


def theirs(levels, seed, recipes=RECIPES):
    stated = [(level.predictions.to_dict(), level.value) for level in levels]
    return their_session(stated, "boat", recipes.ingredients, ITEMS, LISTED, seed)


def settings(keep_top=1, tie_order=LISTED):
    return PlannerSettings("authors", 4, 100_000, ScoreRule("authors", len(LOCATIONS), 3, make_penalty=False),
                           keep_top=keep_top, tie_order=tie_order)


def levels_of(*mappings):
    return [Level(k, VALUES[k], Beliefs.from_dict(ITEMS, LOCATIONS, m)) for k, m in enumerate(mappings)]


def assert_same_plans_run(levels, seeds, keep_top=1, recipes=RECIPES):
    for seed in seeds:
        want = theirs(levels, seed, recipes)[:keep_top]
        assert ours(levels, settings(keep_top), seed, recipes)[:keep_top] == want, f"seed {seed}"


# ----------------------------------------------------------------------------- random states

places = st.lists(st.sampled_from(LOCATIONS), unique=True, max_size=len(LOCATIONS))


@st.composite
def states(draw):
    """Three levels: the same, wider, or other predictions than the level before (as the
    methods and failed searches make them), often crowded, so that many plans tie."""
    mapping = {item: draw(places) for item in ITEMS}
    out = [mapping]
    for _ in range(2):
        how = draw(st.sampled_from(["same", "wider", "other"]))
        if how == "same":
            mapping = dict(mapping)
        elif how == "wider":
            mapping = {i: sorted(set(locs) | set(draw(places))) for i, locs in mapping.items()}
        else:
            mapping = {item: draw(places) for item in ITEMS}
        out.append(mapping)
    return levels_of(*out)


@settings_(max_examples=400, deadline=None)
@given(states(), st.integers(0, 50), st.integers(1, 4), st.sampled_from([RECIPES, CYCLIC]))
def test_the_plans_that_run_are_theirs_on_random_states(levels, seed, keep_top, recipes):
    assert_same_plans_run(levels, [seed], keep_top, recipes)


# ----------------------------------------------------------------------------- each way ties differ

def test_tied_plans_are_in_their_location_order_before_the_shuffle():
    # the boat anywhere, its ingredients nowhere: four one-location plans tie, in set*_pLoc order
    levels = levels_of({"boat": list(LOCATIONS)})
    assert_same_plans_run(levels, range(12))
    assert_same_plans_run(levels, range(12), keep_top=4)


def test_every_depth_planned_drops_their_last_plan_even_when_the_bar_ends_the_enumeration():
    # every item at two places: the one-location plans of all five depths tie; their last plan,
    # every depth-4 item at the last place in set*_pLoc order, is one of them, and is dropped
    levels = levels_of({item: ["dock", "forest"] for item in ITEMS})
    assert_same_plans_run(levels, range(12))
    assert_same_plans_run(levels, range(12), keep_top=3)


def test_a_level_without_a_plan_leaves_the_pool_unshuffled():
    # the boat predicted nowhere at the middle level: their review leaves the pool as it was,
    # so the ties are shuffled twice, not three times
    somewhere = {"boat": ["dock", "mill", "shed"]}
    levels = levels_of(somewhere, {}, somewhere)
    assert_same_plans_run(levels, range(12))
    assert_same_plans_run(levels, range(12), keep_top=2)


def test_a_plan_that_two_depths_of_a_cyclic_recipe_make_is_pooled_twice():
    # planks and log at the dock only, rope anywhere: depths 1 and 3 (and 2 and 4) list the same
    # plans, which their review keeps twice, so they weigh twice in the shuffle
    levels = levels_of({"boat": ["dock", "forest"], "planks": ["dock"], "log": ["dock"], "rope": list(LOCATIONS)})
    assert_same_plans_run(levels, range(12), recipes=CYCLIC)
    assert_same_plans_run(levels, range(12), keep_top=3, recipes=CYCLIC)


def test_no_plan_at_all_when_no_level_predicts_the_task():
    levels = levels_of({"planks": ["dock"]}, {}, {"stick": ["mill"]})
    assert ours(levels, settings(), 0) == theirs(levels, 0) == []


def test_the_tie_order_must_order_the_maps_locations():
    with pytest.raises(ValueError, match="not an order of the map's locations"):
        ours(levels_of({"boat": ["dock"]}), settings(tie_order=("mill", "shed", "dock")), 0)


# ----------------------------------------------------------------------------- the paper's data

@pytest.fixture(scope="module")
def paper():
    return load_config(PROJECT_ROOT / "configs" / "paper.yaml")


@pytest.mark.parametrize("map_name", ["low", "medium"])   # high: benchmarks/authors_planner.py
def test_the_top_plan_is_theirs_on_the_paper_tasks(paper, world, map_name):
    ctx = MapContext.build(paper, world, map_name)
    recipes, knowledge, params = ctx.recipes, ctx.knowledge, ctx.params
    items = sorted(recipes.order, key=recipes.order.__getitem__)
    assert ctx.tie_order is not None and ctx.tie_order != knowledge.locations
    for method in ("none", "direct", "similarity", "clustering"):
        values = level_values(method, params)
        settings_ = planner_settings(paper, method, len(knowledge.locations), params, ctx.tie_order)
        levels = [Level(k, values[k], construe(method, initial_beliefs(knowledge), Facts(), k, knowledge, params))
                  for k in range(params.levels(method))]
        stated = [(lv.predictions.to_dict(), lv.value) for lv in levels]
        for task in paper.grid.tasks:
            planned = their_plans(stated, task, recipes.ingredients, items, ctx.tie_order)
            for seed in range(3):
                s = plan_session(levels, task, recipes, frozenset(), settings_, seed)
                got = [as_column(p.visits, p.score, ctx.tie_order) for p in s.ranked[:1]]
                assert got == their_ranking(planned, seed)[:1], (method, task, seed)
