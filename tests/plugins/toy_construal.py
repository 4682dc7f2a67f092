"""A toy construal method from outside the harness package, as a researcher would add one: its
function, its parameters and its level values in this one module, and one registration.

``toy``: level 0 is the beliefs as they are; level 1 believes every item at every location. A
config lists this module under ``plugins:`` (with this directory on PYTHONPATH), and then names
``toy`` in ``grid.construals`` or ``clt trial --construal toy``.
"""

from __future__ import annotations

import numpy as np

from harness.construal import Beliefs, ConstrualMethod, ConstrualParams, Facts, Knowledge, apply_facts
from harness.registry import CONSTRUAL_METHODS

#: The method's parameters: one value per level (what the authors' score reads as the level's value).
LEVEL_VALUES = (0.0, 1.0)

#: (level, items) of every call in this process, so a test can see the trial loop dispatch here.
CALLS: list[tuple[int, int]] = []


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge, params: ConstrualParams) -> Beliefs:
    CALLS.append((level, len(beliefs.items)))
    if level == 0:
        return apply_facts(beliefs, facts)
    return apply_facts(beliefs.with_matrix(np.ones_like(beliefs.matrix)), facts)


CONSTRUAL_METHODS.register(ConstrualMethod("toy", construe, lambda params: LEVEL_VALUES, label="toy everywhere",
                                           colour="#ff8800"))
