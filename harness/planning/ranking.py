"""Ranking: plans of every level pooled, de-duplicated, sorted by score, top ties shuffled.

As the authors' ``review`` does after each level: a plan already in the pool (the same
location -> items assignment) is not added again, so the first level to find it keeps it (the
more concrete one, which scores at least as high); the pool is sorted by score, keeping the
order of equal scores; and the plans tied at the top are shuffled with a generator seeded by
the trial seed, so which of equally good plans runs first is repeatable.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

from harness.planning.plans import Plan


def pool(ranked: Sequence[Plan], new: Sequence[Plan], seed: int) -> list[Plan]:
    """``ranked`` with the plans of ``new`` that it lacks, re-sorted and top ties shuffled."""
    seen = {p.visits for p in ranked}
    out = list(ranked)
    for plan in new:
        if plan.visits not in seen:
            seen.add(plan.visits)
            out.append(plan)
    if not out:
        return out
    out.sort(key=lambda p: -p.score)   # stable: equal scores keep their order
    tied = sum(1 for p in out if p.score == out[0].score)
    head = out[:tied]
    random.Random(seed).shuffle(head)
    return head + out[tied:]
