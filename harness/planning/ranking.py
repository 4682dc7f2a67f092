"""Ranking: plans of every level pooled, de-duplicated, sorted by score, top ties shuffled.

As the authors' ``review`` does after each level: a plan already in the pool (the same
location -> items assignment) is not added again, so the first level to find it keeps it (the
more concrete one, which scores at least as high); the pool is sorted by score, keeping the
order of equal scores; and the plans tied at the top are shuffled with a generator seeded by
the trial seed, so which of equally good plans runs first is repeatable. (Under the authors'
expansion a level that listed no plan is not pooled at all, as their ``review`` leaves the pool
unsorted and unshuffled then: :mod:`.planner`.)
"""

from __future__ import annotations

import random
from collections.abc import Sequence

from harness.planning.plans import Plan


class PlanPool:
    """The pooled, ranked plans of one planning session."""

    def __init__(self, seed: int):
        self.seed = seed
        self.ranked: list[Plan] = []
        self._seen: set = set()

    def add(self, new: Sequence[Plan], keep_repeats: bool = False) -> None:
        """Add the plans the pool lacks, re-sort, shuffle the plans tied at the top.

        ``keep_repeats``: a plan ``new`` lists more than once is added each time, as the authors'
        ``review`` compares new plans with the pool as it was only (two depths of a cyclic recipe
        can need the same items).
        """
        known = frozenset(self._seen) if keep_repeats else self._seen
        for plan in new:
            if plan.key not in known:
                self._seen.add(plan.key)
                self.ranked.append(plan)
        out = self.ranked
        if not out:
            return
        out.sort(key=lambda p: -p.score)   # stable: equal scores keep their order
        best = out[0].score
        tied = next((i for i, p in enumerate(out) if p.score != best), len(out))
        head = out[:tied]
        random.Random(self.seed).shuffle(head)
        out[:tied] = head

