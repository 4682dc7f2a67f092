"""A registry: the named entries of one variant axis, in registration order.

Neutral ground, as the rest of :mod:`clt_world`: the harness's axes (construal methods, motions:
:mod:`harness.registry`) and the world's own (map complexities: :mod:`clt_world.maps`) are each one
:class:`Registry`. The built-in entries register when their home module is imported (the
registry imports it the first time it is asked), so this module imports nothing.
"""

from __future__ import annotations

import importlib
import threading
from collections.abc import Iterator, Sequence
from typing import Generic, Protocol, TypeVar


class Named(Protocol):
    """What a registry holds: an entry that knows its name."""

    @property
    def name(self) -> str: ...


E = TypeVar("E", bound=Named)


class NotRegistered(ValueError):
    """A name that no entry of a registry has."""


class Registry(Generic[E]):
    """Named entries of one variant axis, in registration order.

    ``kind`` says what an entry is in messages ("construal method"); ``home`` is the module whose
    import registers the built-in entries.
    """

    def __init__(self, kind: str, home: str):
        self.kind, self.home = kind, home
        self._entries: dict[str, E] = {}
        self._builtins: tuple[str, ...] = ()
        self._home_loaded = False
        self._lock = threading.RLock()

    def register(self, entry: E, *, builtin: bool = False) -> E:
        """Add ``entry``; a second entry of the same name is an error (plugins must not shadow).
        ``builtin``: the home module's own, part of a config's default."""
        with self._lock:
            if entry.name in self._entries and self._entries[entry.name] is not entry:
                raise ValueError(f"{self.kind} {entry.name!r} is registered already")
            self._entries[entry.name] = entry
            if builtin and entry.name not in self._builtins:
                self._builtins += (entry.name,)
        return entry

    def unregister(self, name: str) -> None:
        """Remove an entry (tests that register a toy entry take it out again)."""
        with self._lock:
            self._entries.pop(name, None)

    def _entries_loaded(self) -> dict[str, E]:
        if not self._home_loaded:
            with self._lock:
                if not self._home_loaded:
                    self._home_loaded = True
                    importlib.import_module(self.home)
        return self._entries

    def names(self) -> tuple[str, ...]:
        return tuple(self._entries_loaded())

    def builtins(self) -> tuple[str, ...]:
        """The names the home module registers (a config's default), without any plugin's."""
        self._entries_loaded()
        return self._builtins

    def __iter__(self) -> Iterator[E]:
        return iter(tuple(self._entries_loaded().values()))

    def __len__(self) -> int:
        return len(self._entries_loaded())

    def __contains__(self, name: object) -> bool:
        return name in self._entries_loaded()

    def get(self, name: str) -> E:
        """The entry called ``name``; a :class:`NotRegistered` error listing the registered ones."""
        try:
            return self._entries_loaded()[name]
        except (KeyError, TypeError):
            raise NotRegistered(self.unknown(name)) from None

    def unknown(self, name: object) -> str:
        """The message for a name that is not registered."""
        return (f"{name!r} is not a registered {self.kind} (registered: {', '.join(self.names())}; "
                "a plugin module listed under plugins: registers more)")

    def ordered(self, present: Sequence[str] | set[str]) -> list[str]:
        """The names in ``present``: registered ones in registration order, then the others sorted
        (a results store may hold entries of a plugin this process has not imported)."""
        have = set(present)
        known = [n for n in self.names() if n in have]
        return known + sorted(have - set(known))
