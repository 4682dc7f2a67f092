"""Reading finished trials from one or more results stores (``<dir>/results.sqlite``), read-only
(nothing is written beside a store, so archived stores on read-only disks are read as they are).

A directory without a store is a :class:`NoResultsStore` (a wrong path given); every problem
with a store (not SQLite, not a results store, a row that is not a trial row, no finished
trial) is one :class:`ResultsError`; each names the file and, where there is one, the trial and
field.
"""

from __future__ import annotations

import json
import logging
import sqlite3
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from harness.config import ConfigError
from harness.experiment.store import open_readonly
from clt_world import DataError

log = logging.getLogger(__name__)

STORE_NAME = "results.sqlite"
STORE_COLUMNS = ("key", "config_hash", "condition", "task", "construal", "map", "seed", "status", "row")
CONSTRUALS = ("none", "direct", "similarity", "clustering")
MAPS = ("low", "medium", "high")
RESULTS = ("success", "failure")

#: Trial-row fields the report reads, with the types a row must give them.
NUMBER = (int, float)
ROW_FIELDS: dict[str, tuple[type, ...]] = {
    "trial_id": (str,), "task": (str,), "construal": (str,), "map": (str,), "seed": (int,),
    "plans_per_replan": (int,), "condition": (str,), "config_hash": (str,), "backend": (str,),
    "vector_source": (str,), "code_version": (str,), "start_time": (str,), "end_time": (str,),
    "plan_time_s": NUMBER, "run_time_s": NUMBER, "total_time_s": NUMBER, "ticks": (int,),
    "distance_cm": (int,), "observations": (int,), "planning_sessions": (int,), "no_plan_runs": (int,),
    "plan_runs": (int,), "result": (str,), "last_plan": (list,),
}
#: Fields a row may lack (rows of older stores): the trial's game-traffic record, relative to its store.
OPTIONAL_FIELDS: dict[str, tuple[type, ...]] = {"record": (str, type(None))}
CHOICES = {"construal": CONSTRUALS, "map": MAPS, "result": RESULTS}


class ResultsError(DataError):
    """A results store the report cannot read."""


class NoResultsStore(ConfigError):
    """A results directory given that holds no store (a wrong path, as a usage error)."""


@dataclass(frozen=True)
class Source:
    """One results store: where it is and what it holds besides its finished trials."""
    directory: Path
    store: Path
    done: int
    errors: int
    #: The resolved config of each condition (config_hash -> settings), where the sweep recorded it.
    settings: Mapping[str, dict] = field(default_factory=dict)


def store_path(directory: Path) -> Path:
    """``DIR/results.sqlite``, or DIR itself when it names the store file."""
    return directory if directory.is_file() else directory / STORE_NAME


def read_store(directory: Path) -> tuple[pd.DataFrame, Source]:
    """The store's finished trial rows (status 'done'), one DataFrame row each, plus ``source``
    (the directory as given) and ``store_key``; the store is opened read-only."""
    path = store_path(directory)
    if not path.is_file():
        raise NoResultsStore(f"{path}: no results store here (expected {STORE_NAME} from clt sweep)")
    try:
        con = open_readonly(path)
    except sqlite3.DatabaseError as exc:
        raise ResultsError(f"{path}: not a readable SQLite results store: {exc}") from None
    except sqlite3.Error as exc:
        raise ResultsError(f"{path}: cannot open results store: {exc}") from None
    try:
        columns = {r[1] for r in con.execute("PRAGMA table_info(trials)")}
        if not columns:
            raise ResultsError(f"{path}: not a results store: it has no table 'trials'")
        missing = [c for c in STORE_COLUMNS if c not in columns]
        if missing:
            raise ResultsError(f"{path}: not a results store: table 'trials' has no column(s) {', '.join(missing)}")
        stored = con.execute("SELECT key, status, row FROM trials ORDER BY key").fetchall()
        settings = _settings(path, con)
    except sqlite3.DatabaseError as exc:
        raise ResultsError(f"{path}: not a readable SQLite results store: {exc}") from None
    finally:
        con.close()
    rows = [parse_row(path, key, text) for key, status, text in stored if status == "done"]
    source = Source(directory, path, done=len(rows), errors=sum(1 for _, s, _ in stored if s != "done"),
                    settings=settings)
    if not rows:
        raise ResultsError(f"{path}: no finished trials (status 'done') to report ({source.errors} stored with an error)")
    frame = pd.DataFrame(rows, columns=[*ROW_FIELDS, *OPTIONAL_FIELDS])
    frame["source"] = str(directory)
    frame["store_key"] = [key for key, status, _ in stored if status == "done"]
    return frame, source


def _settings(path: Path, con: sqlite3.Connection) -> dict[str, dict]:
    """The conditions' resolved configs (none in stores written before the sweep recorded them)."""
    if not con.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'conditions'").fetchone():
        return {}
    out = {}
    for config_hash, text in con.execute("SELECT config_hash, settings FROM conditions"):
        try:
            out[config_hash] = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ResultsError(f"{path}: condition {config_hash}: its settings are not JSON ({exc})") from None
    return out


def parse_row(path: Path, key: str, text: str | None) -> dict:
    """One stored trial row, with the fields the report reads checked."""
    try:
        row = json.loads(text) if text is not None else None
    except json.JSONDecodeError as exc:
        raise ResultsError(f"{path}: trial {key}: row is not JSON ({exc})") from None
    if not isinstance(row, dict):
        raise ResultsError(f"{path}: trial {key}: row should be a JSON object, not {text!r:.60}")
    for name, types in ROW_FIELDS.items():
        if name not in row:
            raise ResultsError(f"{path}: trial {key}: row has no field {name!r}")
        value = row[name]
        if isinstance(value, bool) or not isinstance(value, types):
            raise ResultsError(f"{path}: trial {key}: {name} = {value!r} should be "
                               + " or ".join(t.__name__ for t in types))
        if name in CHOICES and value not in CHOICES[name]:
            raise ResultsError(f"{path}: trial {key}: {name} = {value!r} should be one of "
                               + ", ".join(CHOICES[name]))
    for name, types in OPTIONAL_FIELDS.items():
        if not isinstance(row.get(name), types):
            raise ResultsError(f"{path}: trial {key}: {name} = {row[name]!r} should be "
                               + " or ".join(t.__name__ for t in types))
    return {name: row.get(name) for name in (*ROW_FIELDS, *OPTIONAL_FIELDS)}


def read_results(directories: list[Path]) -> tuple[pd.DataFrame, list[Source]]:
    """The finished trials of every store, concatenated in the order given; a store without any
    is an error, as a store that cannot be read."""
    frames, sources, seen = [], [], set()
    for directory in directories:
        if store_path(directory).resolve() in seen:
            log.warning("%s: given twice, read once", store_path(directory))
            continue
        seen.add(store_path(directory).resolve())
        frame, source = read_store(directory)
        frames.append(frame)
        sources.append(source)
    return pd.concat(frames, ignore_index=True), sources
