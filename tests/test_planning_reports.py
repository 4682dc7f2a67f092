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
    assert s.depths == (DepthReport(0, 0, ("cake",), ("sugar",), 0, False),
                        DepthReport(0, 1, ("milk", "egg", "sugar", "wheat"), ("sugar",), 0, False))
    deeper = session(KNOWN, "paper", max_expansions=2)
    (plan,) = deeper.ranked
    assert (plan.depth, plan.level) == (2, 0)
    assert plan.visits == (("kitchen", ("milk",)), ("farm", ("egg", "wheat")), ("store", ("sugar cane",)))
    assert all(d.plans == 1 and d.unpredicted == () and not d.capped for d in deeper.depths)


def test_with_every_ingredient_in_possession_the_plan_is_to_visit_nothing():
    s = session(KNOWN, "paper", possession={"milk", "egg", "wheat", "sugar cane"})
    top = s.ranked[0]
    assert top.visits == () and top.score == 1.0 and top.level == 0
    assert s.depths[0] == DepthReport(0, 0, ("cake",), (), 1, False)
