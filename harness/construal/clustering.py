"""Clustering: per location, centroids of the vectors of the items believed there.

For each location, the vectors of the items believed there are clustered incrementally in
item order: a vector joins the nearest centroid within the threshold (which becomes the
running mean of its members), else it opens a new centroid. An item is predicted at a
location when its vector lies within the threshold of one of that location's centroids.
Items without a vector take part in neither step.
"""

from __future__ import annotations

import numpy as np

from harness.construal.beliefs import Beliefs, Facts, apply_facts
from harness.construal.knowledge import Knowledge, check_axes
from harness.construal.params import WITHIN_TOLERANCE, ConstrualParams, level_value


def _unit(vectors: np.ndarray) -> np.ndarray:
    return vectors / np.linalg.norm(vectors, axis=-1, keepdims=True)


def centroids(vectors: np.ndarray, threshold: float, strict_join: bool = False) -> np.ndarray:
    """Incremental agglomerative clustering of ``vectors`` (rows, in order): the centroids.

    ``strict_join``: join only at distance < threshold (the authors' code), else at <=.
    """
    n, dim = vectors.shape
    sums = np.zeros((n, dim))      # member sums: centroid = sum / count (the running mean)
    counts = np.zeros(n, dtype=int)
    unit = np.zeros((n, dim))      # unit-length centroids, for cosine distances
    used = 0
    for v in vectors:
        if used:
            d = 1.0 - unit[:used] @ (v / np.linalg.norm(v))
            joinable = d < threshold if strict_join else d <= threshold + WITHIN_TOLERANCE
            if joinable.any():
                j = int(np.argmin(np.where(joinable, d, np.inf)))
                sums[j] += v
                counts[j] += 1
                unit[j] = _unit(sums[j])
                continue
        sums[used], counts[used], unit[used] = v, 1, _unit(v)
        used += 1
    return sums[:used] / counts[:used, None]


def location_centroids(beliefs: Beliefs, knowledge: Knowledge, threshold: float,
                       strict_join: bool = False) -> dict[str, np.ndarray]:
    """Each location's centroids, from the items believed there that have a vector."""
    members = beliefs.matrix & knowledge.has_vector[:, None]
    return {loc: centroids(knowledge.vectors[np.flatnonzero(members[:, k])], threshold, strict_join)
            for k, loc in enumerate(beliefs.locations)}


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    check_axes(beliefs, knowledge)
    threshold = level_value(params.clustering_thresholds, level, "clustering thresholds")
    per_location = location_centroids(beliefs, knowledge, threshold, params.clustering_strict_join)
    predicted = np.zeros(beliefs.matrix.shape, dtype=bool)
    owners = np.concatenate([np.full(len(c), k) for k, c in enumerate(per_location.values())]).astype(int)
    if len(owners):
        all_centroids = _unit(np.concatenate(list(per_location.values())))
        with np.errstate(invalid="ignore"):
            near = 1.0 - knowledge.unit_vectors @ all_centroids.T <= threshold + WITHIN_TOLERANCE
        for k in np.unique(owners):
            predicted[:, k] = near[:, owners == k].any(axis=1)
    if params.clustering_keeps_beliefs:
        predicted |= beliefs.matrix
    return apply_facts(beliefs.with_matrix(predicted), facts)
