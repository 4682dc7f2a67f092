"""Direct retrieval: the locations ConceptNet gives an item through RelatedTo hops.

Level ``l`` uses ``params.direct_hops[l]`` hops. By default (the paper: "the next level would
allow for two jumps") a level holds every location reached within that many hops; with
``direct_cumulative`` off it holds only the locations first reached at exactly that hop, which
is what the authors' table lists and their code used. The tables are general knowledge:
what the agent learned enters only through the facts (sightings only when
``direct_uses_facts``, failed searches always, as in the authors' ``recall``).
"""

from __future__ import annotations

from harness.construal.beliefs import Beliefs, Facts, apply_facts
from harness.construal.knowledge import Knowledge, check_axes
from harness.construal.methods import ConstrualMethod
from harness.construal.params import ConstrualParams, level_value


def level_table(knowledge: Knowledge, hops: int, cumulative: bool) -> Beliefs:
    """The direct retrieval predictions for ``hops`` RelatedTo hops, before facts."""
    if not cumulative:
        return knowledge.direct_level(hops)
    return knowledge.direct_level(0).union(*(knowledge.direct_level(h) for h in range(1, hops + 1)))


def construe(beliefs: Beliefs, facts: Facts, level: int, knowledge: Knowledge,
             params: ConstrualParams) -> Beliefs:
    check_axes(beliefs, knowledge)
    hops = level_value(params.direct_hops, level, "direct retrieval hops")
    table = level_table(knowledge, hops, params.direct_cumulative)
    return apply_facts(table, facts, add_sightings=params.direct_uses_facts)


METHOD = ConstrualMethod("direct", construe, lambda params: tuple(float(h) for h in params.direct_hops),
                         label="direct retrieval", colour="#d62728", authors_abstraction=0)
