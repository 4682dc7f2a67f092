"""The report's construal methods and map complexities: which, in what order, labelled and
coloured how, all from the registries (:mod:`harness.registry`), so a report draws however many
methods and maps its stores hold. A name a store holds that this process has not registered (a
plugin not imported here) still gets its row and bar, after the registered ones, under its own
name and a colour of its own.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from harness.registry import CONSTRUAL_METHODS, MAPS

#: Bar colours of methods whose entry is not registered in this process, in turn.
SPARE_COLOURS = ("tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray")


def construals(present: Iterable[str]) -> list[str]:
    """The methods in ``present``, in the report's order (registration order, then the rest sorted)."""
    return CONSTRUAL_METHODS.ordered(set(present))


def maps(present: Iterable[str] = ()) -> list[str]:
    """Every registered map complexity, then any other one in ``present`` (the report's columns)."""
    return MAPS.ordered(set(MAPS.names()) | set(present))


def baseline() -> str:
    """The method the others are tested against (the paper's ``none``: the first built-in)."""
    return CONSTRUAL_METHODS.builtins()[0]


def drop_ends(columns: Iterable[str]) -> tuple[str, str] | None:
    """(least, most complex map) among ``columns``: Figure 5's drop is from the one to the other."""
    have = [m for m in maps(columns) if m in set(columns)]
    return (have[0], have[-1]) if len(have) > 1 else None


def label(name: str, names: Mapping[str, str] | None = None) -> str:
    """How to print a method: ``names`` (the paper's), else its registered label, else its name."""
    if names and name in names:
        return names[name]
    return CONSTRUAL_METHODS.get(name).label if name in CONSTRUAL_METHODS else name


def colour(name: str, order: list[str]) -> str:
    """A method's bar colour: its registered one, else a spare one by its place in ``order``."""
    if name in CONSTRUAL_METHODS:
        return CONSTRUAL_METHODS.get(name).colour
    strangers = [n for n in order if n not in CONSTRUAL_METHODS]
    return SPARE_COLOURS[strangers.index(name) % len(SPARE_COLOURS)]
