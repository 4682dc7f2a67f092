"""What the construal methods know in general (as opposed to what the agent has seen).

A :class:`Knowledge` is a plain frozen holder; the I/O layer (:mod:`harness.knowledge.build`)
reads ConceptNet and the word vectors and builds one per (map, config). Nothing here reads
files: the construal methods stay pure and fast.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from types import MappingProxyType

import numpy as np

from harness.construal.beliefs import Beliefs


class MissingVectorError(KeyError):
    """An item has no word vector in the chosen source (it is never given a zero vector)."""

    def __init__(self, item: str, source: str):
        super().__init__(item)
        self.item, self.source = item, source

    def __str__(self) -> str:
        return f"{self.item!r} has no vector in {self.source}"


def _frozen(array: np.ndarray, dtype: type) -> np.ndarray:
    a = np.array(array, dtype=dtype, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class VectorGroups:
    """``group[i]``: row of item i's vector in ``vectors`` (-1: no vector); ``gram``: their dot
    products; ``norms``: their lengths."""

    group: np.ndarray
    vectors: np.ndarray
    gram: np.ndarray
    norms: np.ndarray


@dataclass(frozen=True, eq=False)
class Knowledge:
    """General knowledge over one map's items and locations.

    ``direct_levels[h]``: the locations ConceptNet gives each item first at h RelatedTo hops
    (h = 0: its own AtLocation edges), as conceptnet.xlsx lists them (not cumulative).
    ``distances``: item x item cosine distance, NaN where either item has no vector.
    ``vectors``: one row per item, NaN rows for items without a vector.
    """

    items: tuple[str, ...]
    locations: tuple[str, ...]
    direct_levels: Mapping[int, Beliefs]
    distances: np.ndarray
    vectors: np.ndarray
    vector_source: str
    missing_vectors: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        n = len(self.items)
        for hop, level in self.direct_levels.items():
            if level.items != tuple(self.items) or level.locations != tuple(self.locations):
                raise ValueError(f"direct level {hop} is over other items or locations than the knowledge")
        distances = _frozen(self.distances, float)
        vectors = _frozen(self.vectors, float)
        if distances.shape != (n, n):
            raise ValueError(f"distance matrix has shape {distances.shape}, expected ({n}, {n})")
        if vectors.ndim != 2 or vectors.shape[0] != n:
            raise ValueError(f"vector matrix has shape {vectors.shape}, expected ({n}, dim)")
        has = ~np.isnan(vectors).any(axis=1)
        listed = {self.items[i] for i in np.flatnonzero(~has)}
        if listed != set(self.missing_vectors):
            raise ValueError("missing_vectors must list exactly the items whose vector rows are NaN")
        object.__setattr__(self, "items", tuple(self.items))
        object.__setattr__(self, "locations", tuple(self.locations))
        object.__setattr__(self, "direct_levels", MappingProxyType(dict(self.direct_levels)))
        object.__setattr__(self, "distances", distances)
        object.__setattr__(self, "vectors", vectors)
        object.__setattr__(self, "missing_vectors", tuple(self.missing_vectors))

    @cached_property
    def has_vector(self) -> np.ndarray:
        """Boolean per item: the item has a vector."""
        a = ~np.isnan(self.vectors).any(axis=1)
        a.setflags(write=False)
        return a

    @cached_property
    def vector_groups(self) -> VectorGroups:
        """Items grouped by identical vectors (many items share a concept), with the groups' Gram
        matrix, so clustering works on a few hundred distinct vectors with dot products only."""
        has = self.has_vector
        unique, inverse = np.unique(self.vectors[has], axis=0, return_inverse=True)
        group = np.full(len(self.items), -1, dtype=int)
        group[has] = inverse.ravel()
        gram = unique @ unique.T
        return VectorGroups(group, unique, gram, np.sqrt(np.diag(gram)))

    @cached_property
    def _index(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.items)}

    def vector(self, item: str) -> np.ndarray:
        """The item's vector; :class:`MissingVectorError` naming the item if it has none."""
        i = self._index.get(item)
        if i is None:
            raise KeyError(f"{item!r} is not an item of this knowledge")
        if not self.has_vector[i]:
            raise MissingVectorError(item, self.vector_source)
        return self.vectors[i]

    def direct_level(self, hop: int) -> Beliefs:
        try:
            return self.direct_levels[hop]
        except KeyError:
            raise KeyError(f"no direct retrieval level for {hop} RelatedTo hop(s); "
                           f"known: {', '.join(map(str, sorted(self.direct_levels)))}") from None


def check_axes(beliefs: Beliefs, knowledge: Knowledge) -> None:
    """Beliefs and knowledge must be over the same items and locations, in the same order."""
    if beliefs.items != knowledge.items or beliefs.locations != knowledge.locations:
        raise ValueError("the beliefs are over other items or locations than the knowledge "
                         f"({len(beliefs.items)} x {len(beliefs.locations)} vs "
                         f"{len(knowledge.items)} x {len(knowledge.locations)})")
