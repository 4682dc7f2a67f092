"""No construal: the beliefs as they are, with the facts applied (the paper's baseline).

Every level gives the same predictions, so plans from levels above 0 add nothing new.
"""

from __future__ import annotations

from harness.construal.beliefs import Beliefs, Facts, apply_facts
from harness.construal.knowledge import Knowledge, check_axes
from harness.construal.methods import ConstrualMethod
from harness.construal.params import ConstrualParams


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    check_axes(beliefs, knowledge)
    return apply_facts(beliefs, facts)


def _levels(params: ConstrualParams) -> int:
    """As many levels as the most of the other methods (each gives the same predictions)."""
    return max(len(params.direct_hops), len(params.similarity_thresholds), len(params.clustering_thresholds))


#: The authors' score reads the similarity thresholds as its level values.
METHOD = ConstrualMethod("none", construe, lambda params: params.similarity_thresholds, label="none",
                         colour="black", level_count=_levels)
