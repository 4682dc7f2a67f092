"""Reading finished trials from one or more results stores (``<dir>/results.sqlite``), read-only
(nothing is written beside a store, so archived stores on read-only disks are read as they are),
through :class:`~harness.experiment.store.ResultStore`, the one definition of the store.

A directory without a store is a :class:`NoResultsStore` (a wrong path given); every problem
with a store (not SQLite, not a results store, a row that is not a trial row, no finished
trial) is one :class:`ResultsError`; each names the file and, where there is one, the trial and
field.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from harness.config import ConfigError
from clt_world import DataError
from harness.experiment.store import FILE_NAME as STORE_NAME
from harness.experiment.store import ResultStore, store_file

log = logging.getLogger(__name__)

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
#: Fields with a closed set of values (a construal or map may be any name, a plugin's too: the report
#: orders and labels them from the registries, :mod:`harness.report.axes`).
CHOICES = {"result": RESULTS}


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
    return store_file(directory)


def read_store(directory: Path) -> tuple[pd.DataFrame, Source]:
    """The store's finished trial rows (status 'done'), one DataFrame row each, plus ``source``
    (the directory as given) and ``store_key``; the store is opened read-only."""
    path = store_path(directory)
    if not path.is_file():
        raise NoResultsStore(f"{path}: no results store here (expected {STORE_NAME} from clt sweep)")
    try:
        with ResultStore(path, readonly=True) as store:
            stored = store.keyed_rows()
            errors = store.error_count()
            settings = store.settings()
    except DataError as exc:
        raise ResultsError(str(exc)) from None
    rows = [check_row(path, key, row) for key, row in stored]
    source = Source(directory, path, done=len(rows), errors=errors, settings=settings)
    if not rows:
        raise ResultsError(f"{path}: no finished trials (status 'done') to report ({source.errors} stored with an error)")
    frame = pd.DataFrame(rows, columns=[*ROW_FIELDS, *OPTIONAL_FIELDS])
    frame["source"] = str(directory)
    frame["store_key"] = [key for key, _ in stored]
    return frame, source


def check_row(path: Path, key: str, row: object) -> dict:
    """One stored trial row, with the fields the report reads checked."""
    if not isinstance(row, dict):
        raise ResultsError(f"{path}: trial {key}: row should be a JSON object, not {row!r:.60}")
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
