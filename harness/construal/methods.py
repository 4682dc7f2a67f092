"""What a construal method is to the rest of the harness: one entry of the construal registry.

An entry says how the method construes (its function), how many levels it has and what value each
level carries into the authors' plan score (a hop count or a threshold, read from its parameters),
and how the report shows it. The built-in four are registered by :mod:`harness.construal`; a
plugin module registers another with ``CONSTRUAL_METHODS.register(ConstrualMethod(...))``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from harness.construal.beliefs import Beliefs, Facts
from harness.construal.knowledge import Knowledge
from harness.construal.params import ConstrualParams
from harness.registry import CONSTRUAL_METHODS

Construe = Callable[[Beliefs, Facts, int, Knowledge, ConstrualParams], Beliefs]


@dataclass(frozen=True)
class ConstrualMethod:
    """One construal method.

    ``level_values(params)``: each level's value (hops or threshold), one per level unless
    ``levels`` says otherwise; ``colour``: its Figure 5 bars; ``authors_abstraction``: the
    authors' ``iAbs`` code (None: an empty cell, as their ``none``).
    """
    name: str
    construe: Construe
    level_values: Callable[[ConstrualParams], tuple[float, ...]]
    label: str
    colour: str
    authors_abstraction: int | None = None
    level_count: Callable[[ConstrualParams], int] | None = None

    def levels(self, params: ConstrualParams) -> int:
        """How many construal levels the method has under ``params``."""
        if self.level_count is not None:
            return self.level_count(params)
        return len(self.level_values(params))


def method(name: str) -> ConstrualMethod:
    """The registered construal method called ``name`` (an error lists the registered ones)."""
    return CONSTRUAL_METHODS.get(name)


def authors_loop_order() -> dict[str, int]:
    """Each method's place in the authors' trial loop: their abstractions 0, 1, 2, then the
    methods without one (``none``, then plugins) in registration order."""
    entries = list(CONSTRUAL_METHODS)
    ranked = sorted(range(len(entries)), key=lambda k: (entries[k].authors_abstraction is None,
                                                          entries[k].authors_abstraction or 0, k))
    return {entries[k].name: place for place, k in enumerate(ranked)}
