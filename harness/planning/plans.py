"""Plans: every way of assigning each needed item to one of its predicted locations.

A plan is grouped as location -> items (the locations in map order, the items in table order),
so two plans are the same plan exactly when they send the same items to the same places. The
number of assignments is the product of the items' location counts, tens of thousands at a deep
depth of a crowded map, so they are enumerated lazily, fewest distinct locations first (only
the plans tied at the top score can run, and fewer locations score higher under both scores),
and the enumeration stops at a cap, which the caller reports.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass

Visits = tuple[tuple[str, tuple[str, ...]], ...]   # ((location, (items...)), ...)


@dataclass(frozen=True)
class Plan:
    """Where to look for what, and how the plan was made (for scoring and for the trial row)."""
    visits: Visits
    depth: int          # recipe expansion depth the items come from
    level: int          # construal level (0 = most concrete) whose predictions it uses
    score: float = 0.0

    @property
    def n_locations(self) -> int:
        return len(self.visits)

    @property
    def items(self) -> tuple[str, ...]:
        return tuple(i for _, items in self.visits for i in items)

    def describe(self) -> str:
        return "; ".join(f"{loc}: {', '.join(items)}" for loc, items in self.visits) or "(nothing to visit)"


def assignments(needed: Sequence[str], options: Mapping[str, Sequence[str]],
                locations: Sequence[str]) -> Iterator[Visits]:
    """Every assignment of each needed item to one of ``options[item]``, as location -> items,
    fewest distinct locations first (then in a fixed order). Nothing when an item has no option.

    Iterative deepening on the number of distinct locations k: a depth-first search over the
    items that may open at most k locations and must open exactly k, so each assignment comes
    out once, in the round of its own location count.
    """
    index = {loc: k for k, loc in enumerate(locations)}
    # items with the fewest options first: the search fails early where it must
    order = sorted(range(len(needed)), key=lambda i: (len(options[needed[i]]), i))
    opts = [sorted({index[loc] for loc in options[needed[i]]}) for i in order]
    if not needed or any(not o for o in opts):
        return
    n = len(order)
    chosen = [0] * n

    def search(i: int, used: int, count: int, k: int) -> Iterator[None]:
        if i == n:
            if count == k:
                yield None
            return
        if count + (n - i) < k:          # too few items left to open k locations
            return
        full = count == k
        for loc in opts[i]:
            bit = 1 << loc
            if used & bit:
                chosen[i] = loc
                yield from search(i + 1, used, count, k)
            elif not full:
                chosen[i] = loc
                yield from search(i + 1, used | bit, count + 1, k)

    for k in range(1, min(n, len(locations)) + 1):
        for _ in search(0, 0, 0, k):
            yield _group(needed, order, chosen, locations)


def _group(needed: Sequence[str], order: list[int], chosen: list[int], locations: Sequence[str]) -> Visits:
    at: dict[int, list[str]] = {}
    for pos, i in enumerate(order):
        at.setdefault(chosen[pos], []).append(needed[i])
    rank = {name: i for i, name in enumerate(needed)}
    return tuple((locations[k], tuple(sorted(at[k], key=rank.__getitem__))) for k in sorted(at))


def enumerate_plans(needed: Sequence[str], options: Mapping[str, Sequence[str]], locations: Sequence[str],
                    cap: int) -> tuple[list[Visits], bool]:
    """At most ``cap`` assignments (fewest locations first) and whether the cap cut some off."""
    out: list[Visits] = []
    for visits in assignments(needed, options, locations):
        if len(out) == cap:
            return out, True
        out.append(visits)
    return out, False
