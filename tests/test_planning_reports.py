"""What a planning session reports per (level, depth), which the narration and the trial row read:
needed and unpredicted items, plans, and where the depth limit stops the paper's expansion."""

from __future__ import annotations

from harness.planning import DepthReport
from test_planning import session

#: sugar has no predicted location of its own: it is made of sugar cane (believed at the store)
KNOWN = {"milk": ["kitchen"], "egg": ["farm"], "sugar cane": ["store"], "wheat": ["farm"]}


def test_the_authors_expansion_reports_the_depth_that_ended_it():
    s = session({**KNOWN, "cake": ["store"]}, "authors")
    assert s.depths == (
        DepthReport(0, 0, ("cake",), (), 1, False),
        DepthReport(0, 1, ("milk", "egg", "sugar", "wheat"), ("sugar",), 0, False))
    assert [p.visits for p in s.ranked] == [(("store", ("cake",)),)]


def test_the_papers_expansion_stops_at_the_depth_limit_and_names_what_is_still_unpredicted():
    s = session(KNOWN, "paper", max_expansions=1)
    assert s.ranked == ()
    assert s.depths == (DepthReport(0, 0, ("cake",), ("sugar",), 0, False, expanded=("cake",)),
                        DepthReport(0, 1, ("milk", "egg", "sugar", "wheat"), ("sugar",), 0, False))
    deeper = session(KNOWN, "paper", max_expansions=2)
    (plan,) = deeper.ranked
    assert (plan.depth, plan.level) == (2, 0)
    assert plan.visits == (("kitchen", ("milk",)), ("farm", ("egg", "wheat")), ("store", ("sugar cane",)))
    assert all(d.plans == 1 and d.unpredicted == () and not d.capped for d in deeper.depths)


def test_with_every_ingredient_in_possession_the_plan_is_to_visit_nothing():
    s = session(KNOWN, "paper", possession={"milk", "egg", "wheat", "sugar cane"})
    top = s.ranked[0]
    assert top.visits == () and top.score == 1.0 and top.level == 0 and top.depth == 0
    assert s.depths[0] == DepthReport(0, 0, ("cake",), (), 1, False)


def test_an_ingredient_in_possession_is_not_expanded_further():
    s = session(KNOWN, "paper", possession={"sugar"})
    assert [d.depth for d in s.depths] == [0, 1]                   # no depth re-expands the sugar
    assert all("sugar cane" not in p.needed and "sugar" not in p.needed for p in s.ranked)
    assert s.ranked[0].visits == (("kitchen", ("milk",)), ("farm", ("egg", "wheat")))


def test_plans_made_by_hand_and_told_in_words():
    from harness.planning import Plan

    plan = Plan.of((("farm", ("egg", "wheat")), ("kitchen", ("milk",))), ("kitchen", "farm", "store"))
    assert plan.needed == ("egg", "wheat", "milk") and plan.where == (1, 1, 0)
    assert (plan.n_locations, plan.depth, plan.level, plan.score) == (2, 0, 0, 0.0)
    assert plan.visits == (("kitchen", ("milk",)), ("farm", ("egg", "wheat")))       # in map order
    assert plan.describe() == "kitchen: milk; farm: egg, wheat"
    assert Plan.of((), ("kitchen",)).describe() == "(nothing to visit)"
    deep = Plan.of((("store", ("sugar cane",)),), ("kitchen", "store"), depth=2, level=1, score=0.5)
    assert (deep.depth, deep.level, deep.score, deep.n_locations) == (2, 1, 0.5, 1)


def test_hand_made_recipes_are_checked_against_their_items():
    import pytest

    from harness.planning import Recipes

    r = Recipes.from_mapping({"cake": ["milk", "egg", "milk"], "egg": []}, ("cake", "milk", "egg"))
    assert dict(r.ingredients) == {"cake": ("milk", "egg")}        # repeats once, empty recipes none
    assert dict(r.order) == {"cake": 0, "milk": 1, "egg": 2}
    assert r.sorted(["egg", "cake", "egg"]) == ("cake", "egg")
    with pytest.raises(KeyError, match="recipes name items that are not listed: flour, pie"):
        Recipes.from_mapping({"pie": ["flour", "milk"]}, ("milk",))


def test_the_authors_expansion_drops_only_the_last_plan_of_the_deepest_depth():
    s = session({**KNOWN, "cake": ["store"], "sugar": ["kitchen", "store"]}, "authors", max_expansions=1)
    assert [d.plans for d in s.depths] == [1, 2]           # depth 1: the sugar at the kitchen or at the store
    assert len(s.ranked) == 2                              # the cake's plan and one of depth 1's two
    assert sorted(p.depth for p in s.ranked) == [0, 1]


def test_a_depth_cut_short_by_the_bar_says_so():
    from harness.construal import Beliefs
    from harness.planning import Level, PlannerSettings, ScoreRule, plan_session
    from test_planning import ITEMS, LOCATIONS, RECIPES

    believed = Beliefs.from_dict(ITEMS, LOCATIONS, {**KNOWN, "cake": ["store"]})
    settings = PlannerSettings("paper", 2, 1000, ScoreRule("paper", len(LOCATIONS), 3), keep_top=1)
    s = plan_session([Level(0, 0.0, believed)], "cake", RECIPES, frozenset(), settings, 0)
    assert [p.visits for p in s.ranked] == [(("store", ("cake",)),)]
    assert s.depths[0].below_bar is False and s.depths[0].plans == 1
    assert all(d.below_bar and d.plans == 0 for d in s.depths[1:])     # three locations cannot beat one
