"""One planning session: from the predictions of every construal level to ranked plans.

For each level (most concrete first) and each recipe depth, the needed items are assigned to
their predicted locations (:mod:`.plans`), scored (:mod:`.scoring`) and pooled (:mod:`.ranking`).
Which depths are planned is ``expansion``:

- ``authors`` (their ``plan()`` and ``review()``): depth d+1 is tried only while depth d produced
  a plan, i.e. every item needed at depth d is predicted somewhere; the first depth with an
  unpredicted item contributes no plan and ends the expansion, so a task item with no predicted
  location has no plan at all. Nothing is ever in possession (their list is never filled). Their
  ties are kept as they broke them: each depth's plans are listed in their ``itertools.product``
  order (items in table order, each item's locations in ``tie_order``, conceptnet.xlsx's
  ``set*_pLoc``), which the pool's stable sort keeps among equal scores before the seeded
  shuffle; their code drops the last plan of each level's list, normally the empty marker of the
  failed depth, and when every depth up to the limit had plans the last of the deepest depth
  (every item at its last location in that order); and a level with no plan leaves the pool as
  it is, not sorted or shuffled again.
- ``paper`` (the text): every depth is planned; an item with no predicted location is replaced
  by its ingredients, depth by depth, until every needed item is predicted or the depth limit is
  reached (the plan's depth is the deepest expansion it used); items in possession need no visit
  and are not expanded.

Pure: beliefs in, plans out.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

from harness.construal.beliefs import Beliefs
from harness.planning.plans import Plan, enumerate_plans
from harness.planning.ranking import PlanPool
from harness.planning.recipes import Recipes, expansion_depths
from harness.planning.scoring import ScoreRule

EXPANSIONS = ("paper", "authors")


@dataclass(frozen=True)
class PlannerSettings:
    expansion: str            # paper | authors
    max_expansions: int
    plan_cap: int
    score: ScoreRule
    #: how many of the ranked plans matter (the plans run per session); plans that cannot rank
    #: among them are not enumerated. None: enumerate every plan (up to the cap).
    keep_top: int | None = None
    #: ``authors`` expansion: the map's locations in the order the authors' planner listed them
    #: (conceptnet.xlsx ``set*_pLoc``), which decides the order of tied plans before the seeded
    #: shuffle. None: the map's order.
    tie_order: tuple[str, ...] | None = None


@dataclass(frozen=True)
class DepthReport:
    """What one (level, depth) contributed, for the narration and the trial row."""
    level: int
    depth: int
    needed: tuple[str, ...]
    unpredicted: tuple[str, ...]    # needed items with no predicted location (no plan then)
    plans: int
    capped: bool
    below_bar: bool = False         # the rest of its plans could not rank among those that run
    #: ``paper`` expansion: items predicted nowhere, replaced by their ingredients (which ``needed``
    #: then holds, or, when an ingredient is predicted nowhere either, the items before replacing)
    expanded: tuple[str, ...] = ()


@dataclass(frozen=True)
class PlanningSession:
    ranked: tuple[Plan, ...]
    depths: tuple[DepthReport, ...]

    @property
    def capped_depths(self) -> int:
        return sum(1 for d in self.depths if d.capped)


@dataclass(frozen=True)
class Level:
    """One construal level's predictions and its value (hops or threshold) for scoring."""
    index: int
    value: float
    predictions: Beliefs


def plan_session(levels: Sequence[Level], task: str, recipes: Recipes, possession: frozenset[str],
                 settings: PlannerSettings, seed: int) -> PlanningSession:
    if settings.expansion not in EXPANSIONS:
        raise ValueError(f"expansion {settings.expansion!r} is not one of {', '.join(EXPANSIONS)}")
    ranking = PlanPool(seed)
    reports: list[DepthReport] = []
    bar = _Bar(settings.keep_top)
    for level in levels:
        if settings.expansion == "authors":
            plans, listed = _authors_level(level, task, recipes, settings, reports, bar)
            if listed:                 # else their review leaves the pool as it is
                ranking.add(plans, keep_repeats=True)
        else:
            ranking.add(_paper_level(level, task, recipes, possession, settings, reports, bar))
    return PlanningSession(tuple(ranking.ranked), tuple(reports))


class _Bar:
    """The score a plan must reach to rank among the first ``keep_top`` of the session.

    Holds the ``keep_top`` best scores of the distinct plans made so far. A plan scoring below
    all of them can never rank among the first ``keep_top``: plans are only ever added, sorting
    keeps it below them, and the shuffle touches only the plans tied at the top. Since a depth's
    plans score lower with every extra location, its enumeration stops at the first location
    count whose score is below the bar.
    """

    def __init__(self, keep_top: int | None):
        self.keep_top = keep_top
        self.best: list[float] = []        # min-heap of the best scores
        self.seen: set = set()

    def low(self, score: float) -> bool:
        return (self.keep_top is not None and len(self.best) >= self.keep_top and score < self.best[0])

    def offer(self, plans: Sequence[Plan]) -> None:
        if self.keep_top is None:
            return
        for p in plans:
            if p.key in self.seen:
                continue
            self.seen.add(p.key)
            if len(self.best) < self.keep_top:
                heapq.heappush(self.best, p.score)
            elif p.score > self.best[0]:
                heapq.heapreplace(self.best, p.score)


def _plans(level: Level, needed: tuple[str, ...], depth: int, settings: PlannerSettings,
           reports: list[DepthReport], report_depth: int, bar: _Bar,
           expanded: tuple[str, ...] = ()) -> tuple[list[Plan], str]:
    b = level.predictions
    options = {item: b.locations_of(item) for item in needed}

    def score(n: int) -> float:        # a score depends on the location count alone here
        return settings.score(n, depth, level.index, level.value)

    found, ended = enumerate_plans(needed, options, b.locations, settings.plan_cap,
                                   wanted=lambda n: not bar.low(score(n)))
    reports.append(DepthReport(level.index, report_depth, needed, (), len(found), ended == "capped",
                               ended == "unwanted", expanded))
    scores = {n: score(n) for n in {a.n_locations for a in found}}
    plans = [Plan(needed, a.where, b.locations, a.n_locations, depth, level.index, scores[a.n_locations])
             for a in found]
    return plans, ended


def _authors_level(level: Level, task: str, recipes: Recipes, settings: PlannerSettings,
                   reports: list[DepthReport], bar: _Bar) -> tuple[list[Plan], bool]:
    """The level's plans (those the bar lets through), in their order, and whether their
    ``plan()`` listed any plan at all for it (when not, their ``review`` leaves the pool alone)."""
    b = level.predictions
    rank = _tie_ranks(b.locations, settings.tie_order)

    def product_order(plan: Plan) -> tuple[int, ...]:
        return tuple(rank[k] for k in plan.where)

    plans: list[Plan] = []
    listed = 0                         # plans their plan() lists, the dropped last one not counted
    for depth, needed in enumerate(expansion_depths(recipes, task, settings.max_expansions)):
        options = [[b.location_index(loc) for loc in b.locations_of(i)] for i in needed]
        if not all(options):
            unpredicted = tuple(i for i, o in zip(needed, options) if not o)
            reports.append(DepthReport(level.index, depth, needed, unpredicted, 0, False))
            return plans, listed > 0   # their empty marker, dropped as the last plan
        made, _ = _plans(level, needed, depth, settings, reports, depth, bar)
        made.sort(key=product_order)
        listed += math.prod(len(o) for o in options)
        if depth == settings.max_expansions:
            # every depth had plans: their last plan is the deepest depth's last in product
            # order, each item at its last location (not made when the bar ended the enumeration)
            last = tuple(max(o, key=rank.__getitem__) for o in options)
            made = [p for p in made if p.where != last]
            listed -= 1
        bar.offer(made)
        plans += made
    return plans, listed > 0           # the recipes ran out: their next depth was an empty marker


def _tie_ranks(locations: Sequence[str], tie_order: Sequence[str] | None) -> list[int]:
    """Each of ``locations``' position in ``tie_order`` (None: the map's own order)."""
    if tie_order is None:
        return list(range(len(locations)))
    if sorted(tie_order) != sorted(locations):
        raise ValueError(f"tie order {', '.join(tie_order)} is not an order of the map's locations "
                         f"{', '.join(locations)}")
    position = {loc: n for n, loc in enumerate(tie_order)}
    return [position[loc] for loc in locations]


def _paper_level(level: Level, task: str, recipes: Recipes, possession: frozenset[str],
                 settings: PlannerSettings, reports: list[DepthReport], bar: _Bar) -> list[Plan]:
    plans: list[Plan] = []
    for depth, frontier in enumerate(expansion_depths(recipes, task, settings.max_expansions, possession)):
        expanded: list[str] = []
        resolved = _resolve(frontier, level.predictions, recipes, possession, settings.max_expansions - depth,
                            expanded)
        if isinstance(resolved, _Unresolved):
            reports.append(DepthReport(level.index, depth, frontier, resolved.items, 0, False,
                                       expanded=tuple(expanded)))
            continue
        needed, extra = resolved
        if not needed:                 # everything needed is in possession: nothing to visit
            reports.append(DepthReport(level.index, depth, frontier, (), 1, False))
            made = [Plan.of((), level.predictions.locations, depth, level.index,
                            settings.score(0, depth, level.index, level.value))]
        else:
            made, _ = _plans(level, needed, depth + extra, settings, reports, depth, bar, tuple(expanded))
        bar.offer(made)
        plans += made
    return plans


@dataclass(frozen=True)
class _Unresolved:
    items: tuple[str, ...]


def _resolve(items: Sequence[str], predictions: Beliefs, recipes: Recipes, possession: frozenset[str],
             remaining: int, expanded: list[str]) -> tuple[tuple[str, ...], int] | _Unresolved:
    """The items to look for: in possession dropped, predicted kept, unpredicted replaced by their
    ingredients while depth remains (each so replaced is added to ``expanded``); (items, deepest
    extra expansion), or the items left unresolved."""
    out: list[str] = []
    extra = 0
    for item in items:
        if item in possession:
            continue
        if predictions.locations_of(item):
            out.append(item)
        elif recipes.has_recipe(item) and remaining > 0:
            expanded.append(item)
            sub = _resolve(recipes.ingredients[item], predictions, recipes, possession, remaining - 1, expanded)
            if isinstance(sub, _Unresolved):
                return sub
            out.extend(sub[0])
            extra = max(extra, sub[1] + 1)
        else:
            return _Unresolved((item,))
    return recipes.sorted(out), extra
