"""The planner on hand-made small worlds, where the right plans, scores and order are known by hand."""

from __future__ import annotations

import itertools
import random

import numpy as np
import pytest
from hypothesis import given
from hypothesis import settings as settings_
from hypothesis import strategies as st

from harness.construal import Beliefs
from harness.planning import (Level, Plan, PlannerSettings, Recipes, ScoreRule, assignments, enumerate_plans,
                              expansion_depths, plan_session, PlanPool)

ITEMS = ("cake", "milk", "egg", "sugar", "wheat", "sugar cane", "bucket")
LOCATIONS = ("kitchen", "farm", "store")
RECIPES = Recipes.from_mapping({"cake": ["milk", "egg", "sugar", "wheat"], "sugar": ["sugar cane"]}, ITEMS)


def beliefs(mapping: dict[str, list[str]]) -> Beliefs:
    return Beliefs.from_dict(ITEMS, LOCATIONS, mapping)


def settings(expansion: str, *, max_expansions: int = 4, cap: int = 1000, scoring: str = "authors",
             make_penalty: bool = False) -> PlannerSettings:
    return PlannerSettings(expansion, max_expansions, cap, ScoreRule(scoring, len(LOCATIONS), 3,
                                                                     make_penalty=make_penalty))


def session(mapping, expansion, possession=frozenset(), seed=0, **kw):
    levels = [Level(0, 0.0, beliefs(mapping))]
    return plan_session(levels, "cake", RECIPES, frozenset(possession), settings(expansion, **kw), seed)


# ----------------------------------------------------------------------------- expansion

def test_recipe_expansion_depth_by_depth_until_no_item_has_a_recipe():
    assert expansion_depths(RECIPES, "cake", 4) == (
        ("cake",), ("milk", "egg", "sugar", "wheat"), ("milk", "egg", "wheat", "sugar cane"))
    assert expansion_depths(RECIPES, "cake", 1) == (("cake",), ("milk", "egg", "sugar", "wheat"))
    assert expansion_depths(RECIPES, "milk", 4) == (("milk",),)
    # an item kept (in possession) is not expanded: depth 2 would only re-expand sugar
    assert expansion_depths(RECIPES, "cake", 4, keep=frozenset({"sugar"})) == (
        ("cake",), ("milk", "egg", "sugar", "wheat"))


def test_recipes_from_truth_xlsx_use_ingredient_names_without_counts(world):
    recipes = Recipes.from_items(world.items)
    assert recipes.ingredients["cake"] == ("milk", "egg", "sugar", "wheat")
    assert expansion_depths(recipes, "dark oak boat", 4) == (
        ("dark oak boat",), ("dark oak planks",), ("dark oak log",))
    assert not recipes.has_recipe("diamond ore")


# ----------------------------------------------------------------------------- enumeration

def brute_force(needed, options):
    """Every assignment by itertools.product, grouped location -> items (map order, item order)."""
    out = set()
    for combo in itertools.product(*(options[i] for i in needed)):
        at = {}
        for item, loc in zip(needed, combo):
            at.setdefault(loc, []).append(item)
        out.add(tuple((loc, tuple(at[loc])) for loc in LOCATIONS if loc in at))
    return out


@pytest.mark.parametrize("options", [
    {"milk": ["kitchen", "farm"], "egg": ["farm"], "sugar": ["kitchen", "store"], "wheat": ["farm", "store"]},
    {"milk": list(LOCATIONS), "egg": list(LOCATIONS), "sugar": list(LOCATIONS), "wheat": list(LOCATIONS)},
    {"milk": ["store"], "egg": ["kitchen"], "sugar": ["farm"], "wheat": ["store", "kitchen"]},
])
def test_every_assignment_once_fewest_locations_first(options):
    needed = ("milk", "egg", "sugar", "wheat")
    got = [Plan(a.needed, a.where, LOCATIONS, a.n_locations, 0, 0, 0.0).visits
           for a in assignments(needed, options, LOCATIONS)]
    assert len(got) == len(set(got)) == int(np.prod([len(options[i]) for i in needed]))
    assert set(got) == brute_force(needed, options)
    counts = [len(v) for v in got]
    assert counts == sorted(counts)


def test_no_assignment_when_an_item_has_no_location():
    assert list(assignments(("milk", "egg"), {"milk": ["farm"], "egg": []}, LOCATIONS)) == []


def test_the_cap_keeps_the_fewest_location_plans_and_says_it_cut():
    options = {i: list(LOCATIONS) for i in ("milk", "egg", "sugar")}
    all_plans, ended = enumerate_plans(("milk", "egg", "sugar"), options, LOCATIONS, cap=1000)
    assert len(all_plans) == 27 and ended == "all"
    first, ended = enumerate_plans(("milk", "egg", "sugar"), options, LOCATIONS, cap=5)
    assert ended == "capped" and first == all_plans[:5]
    few, ended = enumerate_plans(("milk", "egg", "sugar"), options, LOCATIONS, cap=1000, wanted=lambda k: k < 2)
    assert ended == "unwanted" and few == all_plans[:3]
    assert [a.n_locations for a in first] == [1, 1, 1, 2, 2]     # the three one-location plans come first


# ----------------------------------------------------------------------------- scores

def test_paper_score_by_hand():
    rule = ScoreRule("paper", n_total=6, n_levels=3)
    # S = 1 - (n_loc / n_total)(n_level / n_max), levels counted from 1
    assert rule(2, depth=3, level=1, level_value=0.8) == pytest.approx(1 - (2 / 6) * (2 / 3))
    assert rule(1, depth=0, level=0, level_value=0.0) == pytest.approx(1 - (1 / 6) * (1 / 3))
    weighted = ScoreRule("paper", n_total=6, n_levels=3, location_weight=0.5, abstraction_weight=2.0)
    assert weighted(3, 0, 2, 1.0) == pytest.approx(1 - (0.5 * 3 / 6) * (2.0 * 3 / 3))
    assert rule(0, 0, 2, 1.0) == 1.0


def test_authors_score_by_hand():
    with_make = ScoreRule("authors", n_total=6, n_levels=3, make_penalty=True)
    # (1 - 1/4)(1 - 2/18)(1 - 0.8/3) = 0.75 * 0.8889 * 0.7333 = 0.48889, rounded to 3 decimals
    assert with_make(2, depth=1, level=1, level_value=0.8) == 0.489
    without = ScoreRule("authors", n_total=6, n_levels=3, make_penalty=False)
    assert without(2, depth=1, level=1, level_value=0.8) == round((1 - 2 / 18) * (1 - 0.8 / 3), 3) == 0.652
    assert without(1, 4, 2, 2.0) == round((1 - 1 / 18) * (1 - 2 / 3), 3) == 0.315    # direct, 2 hops
    assert without(0, 4, 2, 1.0) == 1.0        # nothing to visit


# ----------------------------------------------------------------------------- ranking

def plan(loc: str, score: float, item: str = "cake") -> Plan:
    return Plan.of(((loc, (item,)),), LOCATIONS, depth=0, level=0, score=score)


def pooled(plans, seed):
    p = PlanPool(seed)
    p.add(plans)
    return p


def test_pool_deduplicates_sorts_and_shuffles_the_top_ties_with_the_seed():
    tied = [plan(loc, 0.9, item) for loc in LOCATIONS for item in ("cake", "milk")]
    low = [plan("farm", 0.5, "egg"), plan("store", 0.7, "egg")]
    pool = pooled(low[:1] + tied + low[1:], seed=7)
    ranked = list(pool.ranked)
    assert [p.score for p in ranked] == [0.9] * 6 + [0.7, 0.5]
    expected = list(tied)
    random.Random(7).shuffle(expected)          # the authors' random.seed(iSeed); random.shuffle(top)
    assert ranked[:6] == expected
    assert pooled(tied, 7).ranked == pooled(tied, 7).ranked
    assert len({tuple(p.visits for p in pooled(tied, s).ranked) for s in range(6)}) > 1
    # a plan already pooled (same visits) is not added again, whatever its score; the next
    # pooling shuffles the top ties again, as the authors' review does after every level
    pool.add([plan("kitchen", 0.95, "cake"), plan("kitchen", 0.2, "sugar")])
    assert len(pool.ranked) == 9 and pool.ranked[0].score == 0.9
    assert sum(1 for p in pool.ranked if p.visits == (("kitchen", ("cake",)),)) == 1
    again = ranked[:6]
    random.Random(7).shuffle(again)
    assert pool.ranked[:6] == again


# ----------------------------------------------------------------------------- sessions

ALL_INGREDIENTS = {"milk": ["kitchen"], "egg": ["farm"], "sugar": ["store"], "wheat": ["farm"]}


@pytest.mark.parametrize("expansion", ["paper", "authors"])
def test_predicted_task_gives_its_own_plan_and_the_ingredient_plans_as_alternatives(expansion):
    s = session({"cake": ["kitchen", "store"], **ALL_INGREDIENTS, "sugar cane": ["farm"]}, expansion,
                max_expansions=1, make_penalty=True)
    plans = {p.visits: p for p in s.ranked}
    ingredients = (("kitchen", ("milk",)), ("farm", ("egg", "wheat")), ("store", ("sugar",)))
    assert (("kitchen", ("cake",)),) in plans and (("store", ("cake",)),) in plans
    if expansion == "paper":
        assert plans[ingredients].depth == 1
        assert plans[ingredients].score == round((1 - 1 / 4) * (1 - 3 / 18), 3)
        assert len(plans) == 3
    else:
        # every depth up to the limit had plans: the authors' code drops the level's last plan,
        # the only depth-1 plan here
        assert len(plans) == 2 and ingredients not in plans
    assert s.ranked[0].n_locations == 1


def test_unpredicted_task_has_no_plan_under_authors_and_ingredient_plans_under_paper():
    mapping = dict(ALL_INGREDIENTS)
    authors = session(mapping, "authors")
    assert authors.ranked == () and authors.depths[0].unpredicted == ("cake",)
    assert len(authors.depths) == 1            # the expansion ended at the first unpredicted depth
    paper = session(mapping, "paper")
    visits = {p.visits for p in paper.ranked}
    assert visits == {(("kitchen", ("milk",)), ("farm", ("egg", "wheat")), ("store", ("sugar",)))}


def test_authors_expansion_continues_while_depths_have_plans():
    mapping = {"cake": ["kitchen"], **ALL_INGREDIENTS}   # sugar cane predicted nowhere
    s = session(mapping, "authors")
    assert [(d.depth, d.plans, d.unpredicted) for d in s.depths] == [
        (0, 1, ()), (1, 1, ()), (2, 0, ("sugar cane",))]
    # the failed depth's empty marker is what their code drops: both real plans stay
    assert len(s.ranked) == 2


def test_paper_replaces_an_unpredicted_item_by_its_ingredients_and_counts_the_depth():
    mapping = {"milk": ["kitchen"], "egg": ["farm"], "wheat": ["farm"], "sugar cane": ["store"]}
    s = session(mapping, "paper", make_penalty=True)
    best = {p.visits: p for p in s.ranked}
    plan = best[(("kitchen", ("milk",)), ("farm", ("egg", "wheat")), ("store", ("sugar cane",)))]
    assert plan.depth == 2        # cake -> sugar -> sugar cane
    # beyond the depth limit nothing is resolved
    assert session(mapping, "paper", max_expansions=1).ranked == ()


def test_items_in_possession_need_no_visit_under_paper_and_are_sought_again_under_authors():
    mapping = {"cake": ["store"], **ALL_INGREDIENTS}
    paper = session(mapping, "paper", possession={"milk", "sugar"})
    assert (("farm", ("egg", "wheat")),) in {p.visits for p in paper.ranked}
    authors = session(mapping, "authors", possession={"milk", "sugar"}, max_expansions=2)
    assert all("milk" in p.needed for p in authors.ranked if p.depth == 1)
    done = session(mapping, "paper", possession={"cake"})
    assert done.ranked[0].visits == () and done.ranked[0].score == 1.0


def test_levels_are_pooled_and_the_more_concrete_level_keeps_a_shared_plan():
    concrete = beliefs({"cake": ["kitchen"]})
    abstract = beliefs({"cake": ["kitchen", "farm"]})
    levels = [Level(0, 0.0, concrete), Level(1, 0.8, abstract), Level(2, 1.0, abstract)]
    s = plan_session(levels, "cake", RECIPES, frozenset(), settings("paper", scoring="paper"), seed=0)
    plans = {p.visits: p for p in s.ranked}
    assert set(plans) == {(("kitchen", ("cake",)),), (("farm", ("cake",)),)}
    assert plans[(("kitchen", ("cake",)),)].level == 0
    assert plans[(("farm", ("cake",)),)].level == 1
    assert s.ranked[0].visits == (("kitchen", ("cake",)),)     # 1 - (1/3)(1/3) beats 1 - (1/3)(2/3)


def test_a_capped_depth_is_counted():
    everywhere = {i: list(LOCATIONS) for i in ITEMS}
    s = session(everywhere, "paper", cap=4, max_expansions=1)
    assert s.capped_depths == 1 and [d.capped for d in s.depths] == [False, True]


# ----------------------------------------------------------------------------- the bar

@st.composite
def planning_worlds(draw):
    mapping = {item: draw(st.lists(st.sampled_from(LOCATIONS), unique=True, max_size=3)) for item in ITEMS}
    abstract = {item: sorted(set(locs) | set(draw(st.lists(st.sampled_from(LOCATIONS), max_size=2))))
                for item, locs in mapping.items()}
    levels = [Level(0, 0.0, beliefs(mapping)), Level(1, 0.8, beliefs(abstract)), Level(2, 1.0, beliefs(abstract))]
    possession = frozenset(draw(st.lists(st.sampled_from(ITEMS[1:]), max_size=2)))
    return levels, possession


@settings_(max_examples=300, deadline=None)
@given(planning_worlds(), st.sampled_from(["paper", "authors"]), st.sampled_from(["paper", "authors"]),
       st.integers(1, 4), st.integers(0, 20), st.booleans())
def test_plans_that_cannot_rank_are_skipped_without_changing_the_plans_that_run(world, expansion, scoring,
                                                                                 keep_top, seed, make):
    levels, possession = world
    full = PlannerSettings(expansion, 4, 10_000, ScoreRule(scoring, 3, 3, make_penalty=make))
    pruned = PlannerSettings(expansion, 4, 10_000, ScoreRule(scoring, 3, 3, make_penalty=make), keep_top=keep_top)
    a = plan_session(levels, "cake", RECIPES, possession, full, seed)
    b = plan_session(levels, "cake", RECIPES, possession, pruned, seed)
    assert [(p.key, p.score) for p in a.ranked[:keep_top]] == [(p.key, p.score) for p in b.ranked[:keep_top]]
    assert len(b.ranked) <= len(a.ranked)


def test_the_bar_skips_the_plans_below_the_best_few():
    everywhere = {i: list(LOCATIONS) for i in ITEMS}
    levels = [Level(0, 0.0, beliefs(everywhere))]
    full = plan_session(levels, "cake", RECIPES, frozenset(), settings("paper", max_expansions=1), 0)
    one = plan_session(levels, "cake", RECIPES, frozenset(),
                       PlannerSettings("paper", 1, 1000, ScoreRule("authors", 3, 3, make_penalty=False), keep_top=1), 0)
    # cake at one of 3 places, then 81 ingredient plans of which 3 use one location: only the
    # one-location plans of both depths tie at the top
    assert len(full.ranked) == 3 + 81 and len(one.ranked) == 3 + 3
    assert {p.key for p in one.ranked} == {p.key for p in full.ranked if p.n_locations == 1}


def test_a_depth_report_names_the_items_replaced_by_their_ingredients():
    mapping = {"milk": ["kitchen"], "egg": ["farm"], "wheat": ["farm"], "sugar cane": ["store"]}
    s = session(mapping, "paper")
    assert [(d.depth, sorted(d.needed), d.expanded) for d in s.depths][:2] == [
        (0, ["egg", "milk", "sugar cane", "wheat"], ("cake", "sugar")),     # cake, then its sugar, replaced
        (1, ["egg", "milk", "sugar cane", "wheat"], ("sugar",))]
    unresolved = session({"milk": ["kitchen"]}, "paper").depths[0]    # cake replaced, then egg predicted nowhere
    assert (unresolved.needed, unresolved.expanded, unresolved.unpredicted) == (("cake",), ("cake",), ("egg",))
    assert all(d.expanded == () for d in session(mapping, "authors").depths)
