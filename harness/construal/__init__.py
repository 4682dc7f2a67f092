"""Construals: from beliefs and facts, predict where each item is at one level of abstraction.

Pure: numpy only, no files, sockets or clocks. Four built-in methods, one module each, each with
the signature ``construe(beliefs, facts, level, knowledge, params) -> Beliefs`` and a ``METHOD``
entry (:class:`.methods.ConstrualMethod`: its function, its levels and their values, its report
label and colour), registered here in this order in :data:`harness.registry.CONSTRUAL_METHODS`:

- ``none``: the beliefs as they are;
- ``direct``: ConceptNet's locations through RelatedTo hops (:mod:`.direct`);
- ``similarity``: locations of items within a cosine distance (:mod:`.similarity`);
- ``clustering``: locations whose item centroids lie within a cosine distance (:mod:`.clustering`).

Facts always win: a failed search removes a prediction, a sighting adds one (except where the
authors' ``direct_uses_facts: false`` is configured).
"""

from __future__ import annotations

from harness.construal import clustering, direct, none, similarity
from harness.construal.beliefs import Beliefs, Facts, apply_facts, initial_beliefs, revise
from harness.construal.knowledge import Knowledge, MissingVectorError
from harness.construal.methods import ConstrualMethod, method
from harness.construal.params import ConstrualParams
from harness.registry import CONSTRUAL_METHODS

__all__ = ["CONSTRUAL_METHODS", "Beliefs", "ConstrualMethod", "ConstrualParams", "Facts", "Knowledge",
           "MissingVectorError", "apply_facts", "construe", "initial_beliefs", "method", "revise"]

# The registration order is the order of the config's default grid and of the report.
for _builtin in (none, direct, similarity, clustering):
    CONSTRUAL_METHODS.register(_builtin.METHOD, builtin=True)


def construe(method: str, beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    """Predicted locations per item by ``method`` at ``level`` (0 = most concrete)."""
    return CONSTRUAL_METHODS.get(method).construe(beliefs, facts, level, knowledge, params)
