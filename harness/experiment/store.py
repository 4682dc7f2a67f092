"""The results store: one SQLite file (WAL) per results directory, one row per trial.

A trial is keyed by (config hash, task, construal, map, seed), so the same condition run again
finds its finished trials, and another condition in the same directory keeps its own. Every row
is committed as its trial ends, so a crash (even ``kill -9``) loses at most the trials that were
running. A trial that raised is stored as an error with its message and the number of attempts;
it is run again by the next sweep, and replaced once it succeeds.

Only the sweep's driver process writes; readers (the report) may read while it does.
"""

from __future__ import annotations

import datetime as _dt
import json
import sqlite3
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from harness.world.files import DataError

FILE_NAME = "results.sqlite"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS trials (
    key TEXT PRIMARY KEY,
    config_hash TEXT NOT NULL,
    condition TEXT NOT NULL,
    task TEXT NOT NULL,
    construal TEXT NOT NULL,
    map TEXT NOT NULL,
    seed INTEGER NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('done', 'error')),
    attempts INTEGER NOT NULL,
    error TEXT,
    row TEXT,
    finished_at TEXT NOT NULL
)
"""
COLUMNS = ("key", "config_hash", "condition", "task", "construal", "map", "seed", "status", "attempts", "error",
           "row", "finished_at")
#: The resolved config of each condition, so the store alone says how its trials were run (the
#: report rebuilds a condition's missions from it for the world census).
_CONDITIONS_SCHEMA = """
CREATE TABLE IF NOT EXISTS conditions (
    config_hash TEXT PRIMARY KEY,
    condition TEXT NOT NULL,
    settings TEXT NOT NULL
)
"""


def trial_key(config_hash: str, task: str, construal: str, map_name: str, seed: int) -> str:
    return f"{config_hash}/{task}/{construal}/{map_name}/{seed}"


class ResultStore:
    """``with ResultStore(dir) as store: ...``; the directory is created when missing."""

    def __init__(self, directory: Path, *, readonly: bool = False):
        self.directory = Path(directory)
        self.path = self.directory / FILE_NAME
        if readonly:
            if not self.path.is_file():
                raise DataError(f"{self.path}: no results store here (run clt sweep with --out {self.directory})")
            self._db = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True)
        else:
            self.directory.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path, timeout=30.0)
        try:
            if not readonly:
                self._db.execute("PRAGMA journal_mode=WAL")
                self._db.execute("PRAGMA synchronous=NORMAL")
                self._db.execute(_SCHEMA)
                self._db.execute(_CONDITIONS_SCHEMA)
                self._db.commit()
            found = [r[1] for r in self._db.execute("PRAGMA table_info(trials)")]
        except sqlite3.DatabaseError as exc:
            self._db.close()
            raise DataError(f"{self.path}: not a results store ({exc})") from None
        if tuple(found) != COLUMNS:
            self._db.close()
            raise DataError(f"{self.path}: not a results store of this harness (table trials has columns "
                            f"{', '.join(found) or 'none'})")

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- writing ---------------------------------------------------------------------------
    def put_row(self, row: dict[str, Any], attempts: int) -> None:
        """Store a finished trial (replacing an earlier error of the same trial)."""
        key = trial_key(row["config_hash"], row["task"], row["construal"], row["map"], row["seed"])
        self._put(key, row["config_hash"], row["condition"], row["task"], row["construal"], row["map"],
                  row["seed"], "done", attempts, None, json.dumps(row, sort_keys=True))

    def put_error(self, config_hash: str, condition: str, task: str, construal: str, map_name: str, seed: int,
                  attempts: int, error: str) -> None:
        """Store a trial that raised (it is run again by the next sweep)."""
        key = trial_key(config_hash, task, construal, map_name, seed)
        self._put(key, config_hash, condition, task, construal, map_name, seed, "error", attempts, error, None)

    def _put(self, *values: Any) -> None:
        now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
        with self._db:
            self._db.execute(f"INSERT OR REPLACE INTO trials ({', '.join(COLUMNS)}) VALUES "
                             f"({', '.join('?' * len(COLUMNS))})", (*values, now))

    def put_condition(self, config_hash: str, condition: str, settings: dict[str, Any]) -> None:
        """Record a condition's resolved config (``harness.config.resolved_settings``)."""
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO conditions (config_hash, condition, settings) VALUES (?, ?, ?)",
                             (config_hash, condition, json.dumps(settings, sort_keys=True)))

    # -- reading ---------------------------------------------------------------------------
    def done_keys(self, config_hash: str | None = None) -> set[str]:
        query = "SELECT key FROM trials WHERE status = 'done'"
        args: tuple = ()
        if config_hash is not None:
            query += " AND config_hash = ?"
            args = (config_hash,)
        return {k for (k,) in self._db.execute(query, args)}

    def rows(self, config_hash: str | None = None) -> Iterator[dict[str, Any]]:
        """The finished trials' rows (of one condition when ``config_hash`` is given)."""
        query = "SELECT key, row FROM trials WHERE status = 'done'"
        args: tuple = ()
        if config_hash is not None:
            query += " AND config_hash = ?"
            args = (config_hash,)
        for key, text in self._db.execute(query + " ORDER BY key", args):
            try:
                yield json.loads(text)
            except (TypeError, ValueError):
                raise DataError(f"{self.path}: trial {key!r}: its row is not valid JSON") from None
