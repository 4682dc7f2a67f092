"""Similarity: an item inherits the believed locations of every item within a cosine distance.

Level ``l`` uses ``params.similarity_thresholds[l]``. An item always keeps its own beliefs;
an item without a vector inherits from nobody and gives to nobody (its distances are NaN).
"""

from __future__ import annotations

import numpy as np

from harness.construal.beliefs import Beliefs, Facts, apply_facts, revise
from harness.construal.knowledge import Knowledge, check_axes
from harness.construal.methods import ConstrualMethod
from harness.construal.params import WITHIN_TOLERANCE, ConstrualParams, level_value


def inheritance(distances: np.ndarray, threshold: float, params: ConstrualParams) -> np.ndarray:
    """``W[i, j]``: item i inherits item j's locations (always true on the diagonal).

    With ``similarity_decimals`` the distances are rounded first and compared exactly, and with
    ``similarity_upper_triangle`` only j > i counts: both as the authors' filter matrix did.
    """
    if params.similarity_decimals is not None:
        within = np.round(distances, params.similarity_decimals) <= threshold
    else:
        within = distances <= threshold + WITHIN_TOLERANCE
    if params.similarity_upper_triangle:
        within = np.triu(within, k=1)
    np.fill_diagonal(within, True)
    return within


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    check_axes(beliefs, knowledge)
    beliefs = revise(beliefs, facts)   # infer from what is believed after the facts (authors: revise, then reason)
    threshold = level_value(params.similarity_thresholds, level, "similarity thresholds")
    inherits = inheritance(knowledge.distances, threshold, params)
    # per location, any of the items believed there (boolean, no BLAS: a few ms at most)
    predicted = np.zeros(beliefs.matrix.shape, dtype=bool)
    for k in range(len(beliefs.locations)):
        there = np.flatnonzero(beliefs.matrix[:, k])
        if len(there):
            predicted[:, k] = inherits[:, there].any(axis=1)
    return apply_facts(beliefs.with_matrix(predicted), facts)


METHOD = ConstrualMethod("similarity", construe, lambda params: params.similarity_thresholds,
                         label="similarity", colour="#1f1fff", authors_abstraction=1)
