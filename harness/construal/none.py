"""No construal: the beliefs as they are, with the facts applied (the paper's baseline).

Every level gives the same predictions, so plans from levels above 0 add nothing new.
"""

from __future__ import annotations

from harness.construal.beliefs import Beliefs, Facts, apply_facts
from harness.construal.knowledge import Knowledge, check_axes
from harness.construal.params import ConstrualParams


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    check_axes(beliefs, knowledge)
    return apply_facts(beliefs, facts)
