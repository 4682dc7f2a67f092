"""Plans: every way of assigning each needed item to one of its predicted locations.

A plan is read as location -> items (the locations in map order, the items in table order);
two plans are the same plan exactly when they send the same items to the same places. The
number of assignments is the product of the items' location counts, tens of thousands at a deep
depth of a crowded map, so they are enumerated lazily, fewest distinct locations first (only
the plans tied at the top score can run, and fewer locations score higher under both scores),
and the enumeration stops at a cap, which the caller reports.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import NamedTuple

Visits = tuple[tuple[str, tuple[str, ...]], ...]   # ((location, (items...)), ...)


class Assignment(NamedTuple):
    """Each needed item's location, as an index into the map's ``locations``: the compact form a
    planning session handles by the thousand."""
    needed: tuple[str, ...]
    where: tuple[int, ...]
    n_locations: int


class Plan(NamedTuple):
    """Where to look for what, and how the plan was made (for scoring and for the trial row).
    Two plans are the same plan when they send the same items to the same places (:attr:`key`)."""
    needed: tuple[str, ...]
    where: tuple[int, ...]              # per needed item, an index into ``locations``
    locations: tuple[str, ...]          # the map's locations
    n_locations: int
    depth: int                          # recipe expansion depth the items come from
    level: int                          # construal level (0 = most concrete) whose predictions it uses
    score: float

    @classmethod
    def of(cls, visits: Visits, locations: Sequence[str], depth: int = 0, level: int = 0,
           score: float = 0.0) -> Plan:
        """A plan from location -> items over the map's ``locations`` (a no-plan run, a test)."""
        locations = tuple(locations)
        needed = tuple(i for _, items in visits for i in items)
        where = tuple(locations.index(loc) for loc, items in visits for _ in items)
        return cls(needed, where, locations, len(visits), depth, level, score)

    @property
    def key(self) -> tuple[tuple[str, ...], tuple[int, ...]]:
        return (self.needed, self.where)

    @property
    def visits(self) -> Visits:
        """Location -> items, the locations in map order."""
        at: dict[int, list[str]] = {}
        for item, k in zip(self.needed, self.where):
            at.setdefault(k, []).append(item)
        return tuple((self.locations[k], tuple(at[k])) for k in sorted(at))

    def describe(self) -> str:
        return "; ".join(f"{loc}: {', '.join(items)}" for loc, items in self.visits) or "(nothing to visit)"


def assignments(needed: Sequence[str], options: Mapping[str, Sequence[str]],
                locations: Sequence[str]) -> Iterator[Assignment]:
    """Every assignment of each needed item to one of ``options[item]``, fewest distinct
    locations first (then in a fixed order). Nothing when an item has no option.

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
    back = sorted(range(n), key=order.__getitem__)     # position in the search -> position in needed
    needed = tuple(needed)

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
            yield Assignment(needed, tuple(chosen[p] for p in back), k)


def enumerate_plans(needed: Sequence[str], options: Mapping[str, Sequence[str]], locations: Sequence[str],
                    cap: int, wanted: Callable[[int], bool] | None = None) -> tuple[list[Assignment], str]:
    """At most ``cap`` assignments (fewest locations first), and how the enumeration ended:
    ``all``, ``capped`` (the cap cut some off) or ``unwanted``.

    ``wanted(k)``: asked as the plans with k locations begin; False ends the enumeration there
    (the caller knows no plan with k or more locations can rank where it matters).
    """
    out: list[Assignment] = []
    current = 0
    for a in assignments(needed, options, locations):
        if a.n_locations != current:
            current = a.n_locations
            if wanted is not None and not wanted(current):
                return out, "unwanted"
        if len(out) == cap:
            return out, "capped"
        out.append(a)
    return out, "all"
