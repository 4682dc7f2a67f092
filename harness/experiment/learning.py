"""What a trial learns from its plan runs: facts (sightings and failed searches) and possession.

Every item seen anywhere is a sighting at the location it was seen in; every failed search is
a negative fact. ``negative_facts`` says when a search fails:

- ``search``: when a location's search ends without the item. Facts are applied in the order
  they were learned, so a later sighting outweighs an earlier failed search and the reverse;
- ``observation`` (the authors'): at every observation inside the location while the item was
  not yet seen there (:attr:`SearchResult.missed_on_arrival`), unless it had been seen there
  before; and, as their ``revise`` removes failed searches after adding sightings, a failed
  search outlasts any sighting of the same pair, so an item first missed and then found at a
  location is struck off there.

Under identification by type alone a search cannot tell the rows of one Malmo type apart, so
a failed search counts for every row of the sought item's type (as the authors' code did).
Items found by a plan run are in possession when the expansion keeps possession (the paper).
Pure: plan-run results in, facts out.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from harness.agent.plan_run import PlanRunResult
from harness.construal.beliefs import Facts, Pair

NEGATIVE_FACTS = ("search", "observation")


@dataclass
class TrialMemory:
    negative_facts: str
    same_kind: Callable[[str], Iterable[str]]   # an item -> the names a search for it cannot tell apart
    keeps_possession: bool
    sightings: set[Pair] = field(default_factory=set)        # every pair ever seen
    failed: set[Pair] = field(default_factory=set)           # every failed search (observation mode)
    possession: set[str] = field(default_factory=set)
    _facts: Facts = field(default_factory=Facts)             # learned in order (search mode)

    def __post_init__(self) -> None:
        if self.negative_facts not in NEGATIVE_FACTS:
            raise ValueError(f"negative_facts {self.negative_facts!r} is not one of {', '.join(NEGATIVE_FACTS)}")

    def learn(self, run: PlanRunResult) -> None:
        seen_before = set(self.sightings)
        self.sightings.update(run.sightings)
        if self.keeps_possession:
            self.possession.update(item for s in run.searches for item in s.found)
        if self.negative_facts == "observation":
            self.failed.update((name, s.location) for s in run.searches for item in s.missed_on_arrival
                               for name in self.same_kind(item) if (name, s.location) not in seen_before)
            return
        facts = self._facts
        for item, location in run.sightings:
            facts = facts.with_sighting(item, location)
        for item, location in run.failed_searches:
            for name in self.same_kind(item):
                facts = facts.with_failed_search(name, location)
        self._facts = facts

    @property
    def facts(self) -> Facts:
        if self.negative_facts == "observation":
            return Facts(frozenset(self.sightings - self.failed), frozenset(self.failed))
        return self._facts
