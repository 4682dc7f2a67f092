"""The authors' planning session re-derived the plain way, to check the planner against.

chrismcclurg/CLT-Planning, ``models/construal.py`` as ``main.py`` calls it: for each construal
level, ``plan()`` lists, depth by depth, every assignment of the needed items to their predicted
locations (``itertools.product`` over the items in table order, each item's locations in
conceptnet.xlsx's ``set*_pLoc`` order), stops after the first depth with an unpredicted item
(whose one empty column scores 1) or after depth 4, scores each column, and drops the last
column of the list; ``review()`` adds the columns the pool lacks, sorts by score (stable, high
first), shuffles the columns tied at the top with ``random.seed(trial seed)`` and, when ``plan()``
listed nothing, leaves the pool as it was. Nothing is ever in possession, and the make penalty
of every column is 0.

No early cut, no cap, no cleverness: every plan is made. Slow on crowded states, on purpose.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Mapping, Sequence
from typing import NamedTuple

THEIR_DEPTHS = 4          # p0 .. p4


class Column(NamedTuple):
    """One plan as their DataFrame column: the items sought at each ``set*_pLoc`` location, and its score."""
    rows: tuple[tuple[str, ...], ...]
    score: float


def their_score(n_locations: int, level_value: float) -> float:
    if n_locations == 0:
        return 1.0
    return round((1 - 0 / 4) * (1 - n_locations / 18) * (1 - level_value / 3), 3)


def their_next_items(needed: Sequence[str], ingredients: Mapping[str, Sequence[str]],
                     items: Sequence[str]) -> list[str] | None:
    """Their ``R``: the ingredients of the needed items, plus the needed items that use none of
    them; None (their zero vector) when the needed items have no ingredient at all."""
    made_of = {ing for item in needed for ing in ingredients.get(item, ())}
    if not made_of:
        return None
    left_over = {item for item in needed if not made_of & set(ingredients.get(item, ()))}
    return [item for item in items if item in made_of | left_over]


def their_plan(predictions: Mapping[str, Sequence[str]], task: str, ingredients: Mapping[str, Sequence[str]],
               items: Sequence[str], p_loc: Sequence[str], level_value: float) -> list[Column]:
    """Their ``plan()`` for one level: every column in their order, the last one dropped."""
    empty = Column(tuple(() for _ in p_loc), their_score(0, level_value))
    columns: list[Column] = []
    needed: list[str] | None = [task]
    for _ in range(THEIR_DEPTHS + 1):
        options = [[loc for loc in p_loc if loc in predictions.get(item, ())] for item in needed or []]
        if not needed or not all(options):
            columns.append(empty)             # L() of nothing or of an unpredicted item
            break
        for combo in itertools.product(*options):
            at: dict[str, list[str]] = {loc: [] for loc in p_loc}
            for item, loc in zip(needed, combo):
                at[loc].append(item)
            rows = tuple(tuple(at[loc]) for loc in p_loc)
            columns.append(Column(rows, their_score(sum(1 for r in rows if r), level_value)))
        needed = their_next_items(needed, ingredients, items)
    return columns[:-1]                       # p.iloc[:, :-1]


def their_review(new: list[Column], pool: list[Column] | None, seed: int) -> list[Column] | None:
    if not new:
        return pool
    if pool is None:
        plans = list(new)
    else:
        known = {c.rows for c in pool}
        plans = list(pool) + [c for c in new if c.rows not in known]
    plans.sort(key=lambda c: c.score, reverse=True)
    top = max(i for i, c in enumerate(plans) if c.score == plans[0].score) + 1
    head = plans[:top]
    random.Random(seed).shuffle(head)         # random.seed(pInc); random.shuffle(planP_high)
    return head + plans[top:]


Stated = Sequence[tuple[Mapping[str, Sequence[str]], float]]    # per level: item -> locations, level value


def their_plans(levels: Stated, task: str, ingredients: Mapping[str, Sequence[str]], items: Sequence[str],
                p_loc: Sequence[str]) -> list[list[Column]]:
    """Their ``plan()`` of every level (which does not depend on the seed)."""
    return [their_plan(predictions, task, ingredients, items, p_loc, value) for predictions, value in levels]


def their_ranking(planned: Sequence[list[Column]], seed: int) -> list[Column]:
    """Their ranked plans of one session from each level's ``plan()``; [] for no plan."""
    pool = None
    for columns in planned:
        pool = their_review(columns, pool, seed)
    return pool or []


def their_session(levels: Stated, task: str, ingredients: Mapping[str, Sequence[str]], items: Sequence[str],
                  p_loc: Sequence[str], seed: int) -> list[Column]:
    return their_ranking(their_plans(levels, task, ingredients, items, p_loc), seed)


def as_column(visits: Sequence[tuple[str, Sequence[str]]], score: float, p_loc: Sequence[str]) -> Column:
    """One of our plans (location -> items) as their column."""
    at = dict(visits)
    return Column(tuple(tuple(at.get(loc, ())) for loc in p_loc), score)
