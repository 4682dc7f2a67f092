"""The construal registry's entries: looking one up, their level counts, and the authors' loop order."""

from __future__ import annotations

import pytest

from harness.construal import CONSTRUAL_METHODS, ConstrualMethod, ConstrualParams, method
from harness.construal.methods import authors_loop_order
from harness.registry import NotRegistered


def _entry(name: str, abstraction: int | None = None, level_count=None) -> ConstrualMethod:
    return ConstrualMethod(name, lambda *a: None, lambda params: (0.0, 0.5, 1.0), label=name, colour="black",
                           authors_abstraction=abstraction, level_count=level_count)


@pytest.fixture
def registered():
    """Entries registered for one test, taken out again after it."""
    added: list[str] = []

    def add(entry: ConstrualMethod) -> ConstrualMethod:
        CONSTRUAL_METHODS.register(entry)
        added.append(entry.name)
        return entry
    yield add
    for name in added:
        CONSTRUAL_METHODS.unregister(name)


def test_a_method_is_looked_up_by_name_and_an_unknown_name_lists_the_registered_ones():
    assert method("similarity").name == "similarity"
    assert method("direct").label == "direct retrieval"
    with pytest.raises(NotRegistered, match=r"'simil' is not a registered construal method \(registered: none, "
                                            r"direct, similarity, clustering"):
        method("simil")


def test_a_method_has_a_level_per_value_unless_it_counts_its_levels_itself():
    params = ConstrualParams()
    assert _entry("plain").levels(params) == 3
    assert _entry("counted", level_count=lambda p: 5).levels(params) == 5
    assert method("direct").levels(params) == len(params.direct_hops)


def test_the_authors_loop_runs_their_abstractions_in_order_then_the_methods_without_one(registered):
    """Their iAbs 0, 1, 2 are direct, similarity and clustering; none has no iAbs and comes after,
    then other methods without one in registration order; one with a code takes its place by it.
    (Compared by place among the names, as a plugin another test imported may be registered too.)"""
    def ranked() -> list[str]:
        order = authors_loop_order()
        assert sorted(order.values()) == list(range(len(order)))       # places 0..n-1, each once
        return sorted(order, key=order.get)

    builtins = ("direct", "similarity", "clustering", "none")
    assert [n for n in ranked() if n in builtins] == list(builtins)
    assert ranked()[:4] == list(builtins)
    registered(_entry("late"))
    registered(_entry("later"))
    registered(_entry("between", abstraction=1))
    order = ranked()
    assert order[:5] == ["direct", "similarity", "between", "clustering", "none"]
    assert order.index("none") < order.index("late") < order.index("later")
