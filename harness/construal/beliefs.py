"""Beliefs and facts: where the agent thinks items are, and what it has seen.

:class:`Beliefs` is the one data structure every construal method reads and returns: a
boolean matrix, items (truth.xlsx order) by locations (the map's), frozen. :class:`Facts` is
what the agent has learned in a trial: sightings (the item was seen there) and failed
searches (it was looked for there and not found). Facts always win over predictions.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from harness.construal.knowledge import Knowledge

Pair = tuple[str, str]  # (item, location)


@dataclass(frozen=True, eq=False)
class Beliefs:
    """Item x location boolean matrix; ``matrix[i, k]``: item ``items[i]`` may be at ``locations[k]``."""

    items: tuple[str, ...]
    locations: tuple[str, ...]
    matrix: np.ndarray

    def __post_init__(self) -> None:
        m = np.array(self.matrix, dtype=bool, copy=True)
        if m.shape != (len(self.items), len(self.locations)):
            raise ValueError(f"belief matrix has shape {m.shape}, expected "
                             f"({len(self.items)} items, {len(self.locations)} locations)")
        if len(set(self.items)) != len(self.items) or len(set(self.locations)) != len(self.locations):
            raise ValueError("belief axes must not repeat an item or a location")
        m.setflags(write=False)
        object.__setattr__(self, "items", tuple(self.items))
        object.__setattr__(self, "locations", tuple(self.locations))
        object.__setattr__(self, "matrix", m)

    # ------------------------------------------------------------------ construction

    @classmethod
    def empty(cls, items: Iterable[str], locations: Iterable[str]) -> Beliefs:
        items, locations = tuple(items), tuple(locations)
        return cls(items, locations, np.zeros((len(items), len(locations)), dtype=bool))

    @classmethod
    def from_dict(cls, items: Iterable[str], locations: Iterable[str],
                  mapping: Mapping[str, Iterable[str]], drop_unknown_locations: bool = False) -> Beliefs:
        """Beliefs from ``{item: locations}``; items not in the mapping believe nowhere.

        An unknown item is an error; an unknown location is an error unless
        ``drop_unknown_locations`` (sightings off the map are dropped, as the authors' revise did).
        """
        b = cls.empty(items, locations)
        m = np.zeros_like(b.matrix)
        for item, locs in mapping.items():
            i = b.item_index(item)
            for loc in locs:
                if loc in b._location_index:
                    m[i, b._location_index[loc]] = True
                elif not drop_unknown_locations:
                    raise KeyError(f"location {loc!r} (for {item!r}) is not on this map: "
                                   f"{', '.join(b.locations)}")
        return b.with_matrix(m)

    def with_matrix(self, matrix: np.ndarray) -> Beliefs:
        """The same axes with another matrix."""
        return Beliefs(self.items, self.locations, matrix)

    # ------------------------------------------------------------------ reading

    @cached_property
    def _item_index(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.items)}

    @cached_property
    def _location_index(self) -> dict[str, int]:
        return {name: k for k, name in enumerate(self.locations)}

    def item_index(self, item: str) -> int:
        try:
            return self._item_index[item]
        except KeyError:
            raise KeyError(f"{item!r} is not an item of these beliefs") from None

    def location_index(self, location: str) -> int:
        try:
            return self._location_index[location]
        except KeyError:
            raise KeyError(f"location {location!r} is not on this map: {', '.join(self.locations)}") from None

    def locations_of(self, item: str) -> tuple[str, ...]:
        """Where ``item`` may be, in map order."""
        row = self.matrix[self.item_index(item)]
        return tuple(loc for loc, yes in zip(self.locations, row) if yes)

    def items_at(self, location: str) -> tuple[str, ...]:
        """Items that may be at ``location``, in item order."""
        col = self.matrix[:, self.location_index(location)]
        return tuple(self.items[i] for i in np.flatnonzero(col))

    def to_dict(self) -> dict[str, tuple[str, ...]]:
        """``{item: locations}`` for the items believed somewhere."""
        return {item: self.locations_of(item) for i, item in enumerate(self.items) if self.matrix[i].any()}

    def pairs(self) -> frozenset[Pair]:
        rows, cols = np.nonzero(self.matrix)
        return frozenset((self.items[i], self.locations[k]) for i, k in zip(rows, cols))

    # ------------------------------------------------------------------ combining

    def same_axes(self, other: Beliefs) -> bool:
        return self.items == other.items and self.locations == other.locations

    def _check_axes(self, other: Beliefs) -> None:
        if not self.same_axes(other):
            raise ValueError("beliefs over different items or locations cannot be combined")

    def union(self, *others: Beliefs) -> Beliefs:
        m = self.matrix.copy()
        for other in others:
            self._check_axes(other)
            m |= other.matrix
        return self.with_matrix(m)

    def issubset(self, other: Beliefs) -> bool:
        self._check_axes(other)
        return not (self.matrix & ~other.matrix).any()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Beliefs):
            return NotImplemented
        return self.same_axes(other) and bool(np.array_equal(self.matrix, other.matrix))

    def __hash__(self) -> int:
        return hash((self.items, self.locations, self.matrix.tobytes()))

    def __repr__(self) -> str:
        return (f"Beliefs({len(self.items)} items x {len(self.locations)} locations, "
                f"{int(self.matrix.sum())} pairs)")


@dataclass(frozen=True)
class Facts:
    """What the agent learned: sightings and failed searches, as (item, location) pairs.

    The latest fact about a pair wins (an item seen after a failed search is there; one not
    found after a sighting is gone), so a pair is never both a sighting and a failed search.
    """

    sightings: frozenset[Pair] = field(default_factory=frozenset)
    failed_searches: frozenset[Pair] = field(default_factory=frozenset)

    def __post_init__(self) -> None:
        object.__setattr__(self, "sightings", frozenset(self.sightings))
        object.__setattr__(self, "failed_searches", frozenset(self.failed_searches))
        both = self.sightings & self.failed_searches
        if both:
            raise ValueError(f"a pair cannot be both seen and not found: {sorted(both)[:3]}")

    def with_sighting(self, item: str, location: str) -> Facts:
        pair = (item, location)
        return Facts(self.sightings | {pair}, self.failed_searches - {pair})

    def with_failed_search(self, item: str, location: str) -> Facts:
        pair = (item, location)
        return Facts(self.sightings - {pair}, self.failed_searches | {pair})

    def __bool__(self) -> bool:
        return bool(self.sightings or self.failed_searches)


def _mask(beliefs: Beliefs, pairs: frozenset[Pair]) -> np.ndarray:
    """Pairs as a matrix over ``beliefs``' axes; pairs at locations off the map are dropped."""
    m = np.zeros(beliefs.matrix.shape, dtype=bool)
    for item, location in pairs:
        i = beliefs.item_index(item)
        k = beliefs._location_index.get(location)
        if k is not None:
            m[i, k] = True
    return m


def apply_facts(predictions: Beliefs, facts: Facts, add_sightings: bool = True) -> Beliefs:
    """Facts win over predictions: failed searches remove, sightings add (unless ``add_sightings``
    is false, the authors' direct retrieval). Sightings off the map are dropped."""
    if not facts:
        return predictions
    m = predictions.matrix.copy()
    if add_sightings:
        m |= _mask(predictions, facts.sightings)
    m &= ~_mask(predictions, facts.failed_searches)
    return predictions.with_matrix(m)


def revise(beliefs: Beliefs, facts: Facts) -> Beliefs:
    """The authors' revise between plans: add sightings, remove failed searches, keep only the
    map's locations. (The same rule as :func:`apply_facts`: beliefs are level-0 predictions.)"""
    return apply_facts(beliefs, facts)


def initial_beliefs(knowledge: Knowledge) -> Beliefs:
    """What the agent believes before it has seen anything: ConceptNet's direct AtLocation answers
    (level 0, hop 0) restricted to the map, as the authors' ``guess``."""
    return knowledge.direct_level(0)
