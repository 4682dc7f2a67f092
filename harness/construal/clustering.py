"""Clustering: per location, centroids of the vectors of the items believed there.

For each location, the vectors of the items believed there are clustered incrementally in
item order: a vector joins the nearest centroid within the threshold (which becomes the
running mean of its members), else it opens a new centroid. An item is predicted at a
location when its vector lies within the threshold of one of that location's centroids.
Items without a vector take part in neither step.

For speed the clustering works with dot products: a centroid is kept as the dot products of
its member sum with every distinct item vector (the Gram matrix rows of its members, added
up) and its squared length. The cosine distance of any vector to a centroid then needs no
vector arithmetic, and the predictions for all items fall out of the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from harness.construal.beliefs import Beliefs, Facts, apply_facts, revise
from harness.construal.knowledge import Knowledge, VectorGroups, check_axes
from harness.construal.methods import ConstrualMethod
from harness.construal.params import WITHIN_TOLERANCE, ConstrualParams, level_value


@dataclass(frozen=True)
class LocationClusters:
    """The clusters of one location: ``assignment[n]`` is the centroid of the n-th member;
    ``similarity[j, g]`` the cosine similarity of centroid j to distinct vector g."""

    assignment: np.ndarray
    similarity: np.ndarray


def cluster(groups: VectorGroups, members: np.ndarray, threshold: float,
            strict_join: bool = False) -> LocationClusters:
    """Incremental agglomerative clustering of the members' vectors (group ids, in item order).

    ``strict_join``: join only at distance < threshold (the authors' code), else at <=.
    """
    n, g = len(members), len(groups.norms)
    dots = np.zeros((n, g))          # dots[j] = (sum of centroid j's members) . each distinct vector
    sq = np.zeros(n)                 # squared length of that sum
    length = np.zeros(n)
    assignment = np.zeros(n, dtype=int)
    # distance d <= t  <=>  cosine >= 1 - t  <=>  dots[j, v] / length[j] >= (1 - t) * |v|
    bound = 1.0 - threshold if strict_join else 1.0 - threshold - WITHIN_TOLERANCE
    used = 0
    for pos, v in enumerate(members):
        if used:
            scaled = dots[:used, v] / length[:used]
            j = int(scaled.argmax())         # the nearest centroid (first of equals)
            best = scaled[j]
            if best > bound * groups.norms[v] if strict_join else best >= bound * groups.norms[v]:
                sq[j] += 2.0 * dots[j, v] + groups.gram[v, v]
                dots[j] += groups.gram[v]
                length[j] = np.sqrt(sq[j])
                if length[j] <= 1e-12 * groups.norms[v]:
                    # its members cancel out (v and -v, at threshold 2): a centroid with no
                    # direction, within reach of nothing from now on
                    dots[j], length[j] = -np.inf, 1.0
                assignment[pos] = j
                continue
        dots[used], sq[used], assignment[pos] = groups.gram[v], groups.gram[v, v], used
        length[used] = groups.norms[v]
        used += 1
    similarity = dots[:used] / (length[:used, None] * groups.norms[None, :])
    return LocationClusters(assignment, similarity)


def _members(beliefs: Beliefs, groups: VectorGroups, k: int) -> np.ndarray:
    rows = np.flatnonzero(beliefs.matrix[:, k] & (groups.group >= 0))
    return groups.group[rows]


def location_centroids(beliefs: Beliefs, knowledge: Knowledge, threshold: float,
                       strict_join: bool = False) -> dict[str, np.ndarray]:
    """Each location's centroids (the means of their members' vectors), for inspection."""
    groups = knowledge.vector_groups
    out = {}
    for k, loc in enumerate(beliefs.locations):
        members = _members(beliefs, groups, k)
        found = cluster(groups, members, threshold, strict_join)
        count = len(found.similarity)
        sums = np.zeros((count, groups.vectors.shape[1]))
        np.add.at(sums, found.assignment, groups.vectors[members])
        out[loc] = sums / np.bincount(found.assignment, minlength=count)[:, None]
    return out


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    check_axes(beliefs, knowledge)
    beliefs = revise(beliefs, facts)   # cluster what is believed after the facts (authors: revise, then reason)
    threshold = level_value(params.clustering_thresholds, level, "clustering thresholds")
    groups = knowledge.vector_groups
    has = groups.group >= 0
    predicted = np.zeros(beliefs.matrix.shape, dtype=bool)
    for k in range(len(beliefs.locations)):
        found = cluster(groups, _members(beliefs, groups, k), threshold, params.clustering_strict_join)
        if len(found.similarity):
            near = (1.0 - found.similarity <= threshold + WITHIN_TOLERANCE).any(axis=0)
            predicted[has, k] = near[groups.group[has]]
    if params.clustering_keeps_beliefs:
        predicted |= beliefs.matrix
    return apply_facts(beliefs.with_matrix(predicted), facts)


METHOD = ConstrualMethod("clustering", construe, lambda params: params.clustering_thresholds,
                         label="clustering", colour="#1a7f1a", authors_abstraction=2)
