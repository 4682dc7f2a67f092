"""Opening the harness's SQLite caches so that a corrupted file never stops a run.

A cache file that SQLite cannot read (not a database, a malformed image) is named in a WARNING,
moved aside beside itself (``NAME.corrupt``, ``NAME.corrupt-2``, ...: kept for inspection, never
deleted) and replaced by an empty one, which fills again as the harness asks for what it needs.
"""

from __future__ import annotations

import logging
import sqlite3
from pathlib import Path

log = logging.getLogger(__name__)


def open_cache(path: Path | str, schema: str, what: str) -> tuple[sqlite3.Connection, Path | None]:
    """``(connection, where the unreadable old file went or None)`` for the cache at ``path``."""
    try:
        return _open(path, schema), None
    except sqlite3.DatabaseError as exc:
        if str(path) == ":memory:":
            raise
        aside = set_aside(Path(path))
        log.warning("%s %s is not a readable SQLite database (%s); moved it to %s and started an empty one",
                    what, path, exc, aside)
        return _open(path, schema), aside


def _open(path: Path | str, schema: str) -> sqlite3.Connection:
    db = sqlite3.connect(str(path), check_same_thread=False)
    try:
        (verdict,) = db.execute("PRAGMA quick_check(1)").fetchone()
        if verdict != "ok":
            raise sqlite3.DatabaseError(f"integrity check: {verdict}")
        db.executescript(schema)
    except sqlite3.DatabaseError:
        db.close()
        raise
    return db


def set_aside(path: Path) -> Path:
    """Rename ``path`` (and its journal files) to the first free ``.corrupt`` name beside it."""
    n = 1
    while True:
        aside = path.with_name(path.name + (".corrupt" if n == 1 else f".corrupt-{n}"))
        if not aside.exists():
            break
        n += 1
    path.replace(aside)
    for suffix in ("-journal", "-wal", "-shm"):
        side = path.with_name(path.name + suffix)
        if side.exists():
            side.replace(aside.with_name(aside.name + suffix))
    return aside
