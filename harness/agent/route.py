"""The order in which a plan's locations are visited.

- ``listed``: the authors' fixed clockwise order around the town (``clt_world/data/route_order.yaml``),
  filtered to the plan's locations and rotated to start at the entrance nearest to the agent
  (straight-line distance, as their code measured it).
- ``shortest``: the order that minimises the walking distance (A* on the maze) from the agent
  through every entrance, an open path with no return. Exact by dynamic programming over subsets
  (Held-Karp) for up to ``EXACT_LIMIT`` locations; above that, nearest-neighbour construction
  improved by 2-opt, a heuristic (plans rarely need more than a handful of locations).

Pure apart from reading the route order data file once: distances come in as a function.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import lru_cache

from clt_world.files import load_data

EXACT_LIMIT = 10
ROUTE_FILE = "route_order.yaml"

Point = tuple[float, float]


@lru_cache(maxsize=1)
def clockwise_order() -> tuple[str, ...]:
    data, _ = load_data(ROUTE_FILE, ("clockwise",))
    return tuple(data["clockwise"])


def listed_route(names: Sequence[str], entrances: dict[str, Point], here: Point,
                 order: Sequence[str] | None = None) -> list[str]:
    order = clockwise_order() if order is None else order
    unknown = [n for n in names if n not in order]
    if unknown:
        raise ValueError(f"locations not in the clockwise route order: {', '.join(unknown)}")
    ordered = [n for n in order if n in set(names)]
    if not ordered:
        return []
    first = min(range(len(ordered)), key=lambda i: math.dist(here, entrances[ordered[i]]))
    return ordered[first:] + ordered[:first]


def shortest_route(names: Sequence[str], here: Point, entrances: dict[str, Point],
                   distance: Callable[[Point, Point], float]) -> list[str]:
    names = sorted(set(names))
    n = len(names)
    if n <= 1:
        return list(names)
    pts = [entrances[m] for m in names]
    start = [distance(here, p) for p in pts]
    d = [[0.0 if i == j else distance(pts[i], pts[j]) for j in range(n)] for i in range(n)]
    if n <= EXACT_LIMIT:
        order = _held_karp(start, d)
    else:
        order = _two_opt(_nearest_neighbour(start, d), start, d)
    return [names[i] for i in order]


def route_length(order: Sequence[int], start: list[float], d: list[list[float]]) -> float:
    return start[order[0]] + sum(d[a][b] for a, b in zip(order, order[1:]))


def _held_karp(start: list[float], d: list[list[float]]) -> list[int]:
    n = len(start)
    full = (1 << n) - 1
    cost: dict[tuple[int, int], float] = {(1 << i, i): start[i] for i in range(n)}
    parent: dict[tuple[int, int], int] = {}
    for mask in range(1, full + 1):
        for last in range(n):
            if not mask & (1 << last) or (mask, last) not in cost:
                continue
            base = cost[(mask, last)]
            for nxt in range(n):
                if mask & (1 << nxt):
                    continue
                key = (mask | (1 << nxt), nxt)
                c = base + d[last][nxt]
                if c < cost.get(key, math.inf) - 1e-9:
                    cost[key] = c
                    parent[key] = last
    last = min(range(n), key=lambda i: (cost[(full, i)], i))
    order, mask = [last], full
    while (mask, last) in parent:
        prev = parent[(mask, last)]
        mask &= ~(1 << last)
        last = prev
        order.append(last)
    return order[::-1]


def _nearest_neighbour(start: list[float], d: list[list[float]]) -> list[int]:
    n = len(start)
    cur = min(range(n), key=lambda i: start[i])
    order, left = [cur], set(range(n)) - {cur}
    while left:
        cur = min(left, key=lambda j: (d[cur][j], j))
        order.append(cur)
        left.remove(cur)
    return order


def _two_opt(order: list[int], start: list[float], d: list[list[float]]) -> list[int]:
    best, improved = list(order), True
    while improved:
        improved = False
        for i in range(len(best) - 1):
            for j in range(i + 1, len(best)):
                cand = best[:i] + best[i:j + 1][::-1] + best[j + 1:]
                if route_length(cand, start, d) < route_length(best, start, d) - 1e-9:
                    best, improved = cand, True
    return best
