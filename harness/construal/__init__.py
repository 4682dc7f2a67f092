"""Construals: from beliefs and facts, predict where each item is at one level of abstraction.

Pure: numpy only, no files, sockets or clocks. Four methods, one module each, all with the
signature ``construe(beliefs, facts, level, knowledge, params) -> Beliefs``:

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
from harness.construal.params import ConstrualParams

__all__ = ["METHODS", "Beliefs", "ConstrualParams", "Facts", "Knowledge", "MissingVectorError",
           "apply_facts", "construe", "initial_beliefs", "revise"]

METHODS = {"none": none.construe, "direct": direct.construe,
           "similarity": similarity.construe, "clustering": clustering.construe}


def construe(method: str, beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    """Predicted locations per item by ``method`` at ``level`` (0 = most concrete)."""
    try:
        fn = METHODS[method]
    except KeyError:
        raise ValueError(f"construal method {method!r} is not one of {', '.join(METHODS)}") from None
    return fn(beliefs, facts, level, knowledge, params)
