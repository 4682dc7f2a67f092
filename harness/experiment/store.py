"""The results store: one SQLite file per results directory, one row per trial.

A trial is keyed by (config hash, task, construal, map, seed), so the same condition run again
finds its finished trials, and another condition in the same directory keeps its own. Every row
is committed as its trial ends, so a crash (even ``kill -9``) loses at most the trials that were
running. A trial that raised is stored as an error with its message and the number of attempts;
it is run again by the next sweep, and replaced once it succeeds.

The file uses SQLite's rollback journal, not WAL: every commit lands in ``results.sqlite`` itself,
so the file alone (copied, archived, on a read-only disk) holds every finished trial, and reading
it needs no ``-shm`` file beside it. Stores written in WAL mode by earlier versions are switched
over (and their WAL folded in) when a sweep next opens them.

One writer per store: a sweep holds an exclusive lock on ``results.sqlite.lock`` beside the store
while it has it open, and a second one is refused with the first one's pid. Readers (the report)
may read while it writes. A file that is empty, not SQLite, not a store of this harness, or
damaged is refused with one :class:`~clt_world.files.DataError` naming it; it is never
re-created or written over.
"""

from __future__ import annotations

import datetime as _dt
import fcntl
import json
import os
import sqlite3
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from clt_world.files import DataError

FILE_NAME = "results.sqlite"
LOCK_SUFFIX = ".lock"

TRIALS_SCHEMA = """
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
class StoreInUse(RuntimeError):
    """Another process is writing this results store."""


def trial_key(config_hash: str, task: str, construal: str, map_name: str, seed: int) -> str:
    """A trial's key in the store (and, quoted, its record's file name)."""
    return f"{config_hash}/{task}/{construal}/{map_name}/{seed}"


def store_file(where: Path) -> Path:
    """``DIR/results.sqlite``, or ``where`` itself when it names the store file."""
    return where if where.is_file() else where / FILE_NAME


class ResultStore:
    """``with ResultStore(dir) as store: ...``; the directory is created when missing. A writer
    (``readonly=False``) holds the store's lock until :meth:`close`. A reader may be given the
    store file itself (:func:`store_file`)."""

    def __init__(self, directory: Path, *, readonly: bool = False):
        self.path = store_file(Path(directory)) if readonly else Path(directory) / FILE_NAME
        self.directory = self.path.parent
        self._lock: int | None = None
        if readonly:
            if not self.path.is_file():
                raise DataError(f"{self.path}: no results store here (run clt sweep with --out {self.directory})")
            self._db = self._checked(lambda: open_readonly(self.path))
        else:
            self.directory.mkdir(parents=True, exist_ok=True)
            self._lock = _take_lock(self.path)
            try:
                if not self.path.exists():
                    _create(self.path)
                self._db = self._checked(lambda: _open_for_writing(self.path))
            except BaseException:
                self._release()
                raise
        try:
            self._checked(lambda: _check_schema(self.path, self._db))
            if not readonly:
                self._checked(lambda: self._db.execute(_CONDITIONS_SCHEMA))
        except BaseException:
            self.close()
            raise

    def _checked(self, action):
        """``action()``, with any SQLite error as one DataError naming the file."""
        try:
            return action()
        except sqlite3.DatabaseError as exc:
            raise DataError(f"{self.path}: not a results store, or a damaged one ({exc}); it is left as it is: "
                            "move it aside, or give another results directory") from None

    def close(self) -> None:
        db = getattr(self, "_db", None)
        if db is not None:
            db.close()
            self._db = None
        self._release()

    def _release(self) -> None:
        if self._lock is not None:
            os.close(self._lock)          # closing the descriptor releases the lock
            self._lock = None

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
        self._write(f"INSERT OR REPLACE INTO trials ({', '.join(COLUMNS)}) VALUES ({', '.join('?' * len(COLUMNS))})",
                    (*values, now))

    def put_condition(self, config_hash: str, condition: str, settings: dict[str, Any]) -> None:
        """Record a condition's resolved config (``harness.config.resolved_settings``)."""
        self._write("INSERT OR REPLACE INTO conditions (config_hash, condition, settings) VALUES (?, ?, ?)",
                    (config_hash, condition, json.dumps(settings, sort_keys=True)))

    def _write(self, statement: str, values: tuple) -> None:
        def commit() -> None:
            with self._db:
                self._db.execute(statement, values)
        self._checked(commit)

    # -- reading ---------------------------------------------------------------------------
    def done_keys(self, config_hash: str | None = None) -> set[str]:
        return {key for (key,) in self._done("key", config_hash)}

    def rows(self, config_hash: str | None = None) -> Iterator[dict[str, Any]]:
        """The finished trials' rows (of one condition when ``config_hash`` is given), in key order."""
        for _, row in self.keyed_rows(config_hash):
            yield row

    def keyed_rows(self, config_hash: str | None = None) -> list[tuple[str, dict[str, Any]]]:
        """(key, row) of every finished trial (of one condition when ``config_hash`` is given), in key order."""
        out = []
        for key, text in self._done("key, row", config_hash):
            try:
                out.append((key, json.loads(text)))
            except (TypeError, ValueError):
                raise DataError(f"{self.path}: trial {key!r}: its row is not valid JSON") from None
        return out

    def _done(self, columns: str, config_hash: str | None) -> list[tuple]:
        query = f"SELECT {columns} FROM trials WHERE status = 'done'"
        args: tuple = ()
        if config_hash is not None:
            query += " AND config_hash = ?"
            args = (config_hash,)
        return self._checked(lambda: self._db.execute(query + " ORDER BY key", args).fetchall())

    def error_count(self) -> int:
        """Trials stored with an error (run again by the next sweep)."""
        return self._checked(lambda: self._db.execute("SELECT count(*) FROM trials WHERE status = 'error'")
                             .fetchone()[0])

    def settings(self) -> dict[str, dict[str, Any]]:
        """Each condition's resolved config (config hash -> settings); none in stores written before
        the sweep recorded them."""
        def read() -> list[tuple[str, str]]:
            if not self._db.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'conditions'") \
                    .fetchone():
                return []
            return self._db.execute("SELECT config_hash, settings FROM conditions ORDER BY config_hash").fetchall()
        out = {}
        for digest, text in self._checked(read):
            try:
                out[digest] = json.loads(text)
            except ValueError as exc:
                raise DataError(f"{self.path}: condition {digest}: its settings are not JSON ({exc})") from None
        return out


# --------------------------------------------------------------------------- opening

def open_readonly(path: Path) -> sqlite3.Connection:
    """A read-only connection that writes nothing beside the file, so it works on a read-only disk
    too; a WAL-mode store there (from an earlier version) is read as it is (``immutable``), and
    whatever its ``-wal`` file still holds is then not seen."""
    uri = path.resolve().as_uri()
    con = sqlite3.connect(f"{uri}?mode=ro", uri=True)
    try:
        con.execute("SELECT count(*) FROM sqlite_master").fetchone()
        return con
    except sqlite3.OperationalError:        # e.g. a WAL store whose -shm cannot be created
        con.close()
    return sqlite3.connect(f"{uri}?mode=ro&immutable=1", uri=True)


def _take_lock(path: Path) -> int:
    """The writer's lock beside the store (released when the process ends, however it ends)."""
    lock_path = path.with_name(path.name + LOCK_SUFFIX)
    try:
        fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise DataError(f"{lock_path}: cannot open the store's lock: {exc.strerror or exc}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
        os.close(fd)
        raise StoreInUse(f"{path}: another sweep (pid {holder}) is writing this results store; wait for it to end "
                         "or stop it, or give another --out") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
    return fd


def _create(path: Path) -> None:
    """A new, empty store, made beside ``path`` and moved into place whole: a file named
    ``results.sqlite`` is always a complete store (so an empty one is never ours)."""
    part = path.with_name(path.name + ".new")
    part.unlink(missing_ok=True)
    db = sqlite3.connect(part)
    try:
        db.execute("PRAGMA journal_mode=DELETE")
        db.execute(TRIALS_SCHEMA)
        db.execute(_CONDITIONS_SCHEMA)
        db.commit()
    finally:
        db.close()
    os.replace(part, path)


def _check_schema(path: Path, db: sqlite3.Connection) -> None:
    """A store of this harness: a table ``trials`` with the columns of :data:`COLUMNS`."""
    tables = [name for (name,) in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")]
    if "trials" not in tables:
        raise DataError(f"{path}: not a results store of this harness (it holds "
                        f"{'tables ' + ', '.join(tables) if tables else 'no tables'}); it is left as it is: "
                        "give another results directory")
    found = tuple(r[1] for r in db.execute("PRAGMA table_info(trials)"))
    if found != COLUMNS:
        raise DataError(f"{path}: not a results store of this harness (table trials has columns {', '.join(found)})")


def _open_for_writing(path: Path) -> sqlite3.Connection:
    """The existing store, checked before anything is written to it."""
    if path.stat().st_size == 0:
        raise DataError(f"{path}: the file is empty (0 bytes), not a results store (a store is never empty); it "
                        "is left as it is: remove it, or give another results directory")
    db = sqlite3.connect(path, timeout=30.0)
    try:
        _check_schema(path, db)
        problems = [p for (p,) in db.execute("PRAGMA quick_check")]
        if problems != ["ok"]:
            raise sqlite3.DatabaseError(f"damaged: {problems[0]}")
        db.execute("PRAGMA journal_mode=DELETE")      # a WAL store of an earlier version: folded in
        db.execute("PRAGMA synchronous=FULL")
    except BaseException:
        db.close()
        raise
    return db
