"""The trial row: one schema for what a trial did, used by ``clt trial``, the results store and
the report alike.

The fields follow the authors' results file (their ``main.py``: trial, task, abstraction type,
item set, plans per replan, seed, start/end, plan/run/total time, Minecraft ticks and distance,
observations, planning sessions, no-plan runs, runs, result, last plan), named for reading, plus
what a result must carry to be reproduced: the condition, the hash of the resolved config, the
vector source, the options that decide behaviour, the backend and the code version, and one
entry per plan run.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

#: Fields that are wall-clock measurements: two runs of the same trial differ only in these.
WALL_CLOCK_FIELDS = ("start_time", "end_time", "plan_time_s", "run_time_s", "total_time_s")


@dataclass(frozen=True)
class RunEntry:
    """One plan run of a trial."""
    index: int                                  # 1-based, in the trial
    no_plan: bool                               # the fallback search of one random location
    score: float | None
    level: int | None
    depth: int | None
    sought: tuple[tuple[str, tuple[str, ...]], ...]   # the plan: (location, items) in map order
    locations: tuple[str, ...]                  # the route actually taken (search order)
    found: tuple[str, ...]
    not_found: tuple[str, ...]
    outcome: str                                # success | failure
    end_reason: str                             # exited | time_up | quit
    ticks: int
    distance_cm: int
    path_blocks: float
    start: tuple[float, float]
    end: tuple[float, float]


@dataclass(frozen=True)
class TrialRow:
    trial_id: str
    task: str
    construal: str
    map: str
    seed: int
    plans_per_replan: int
    condition: str
    config_hash: str
    vector_source: str
    motion: str
    route: str
    expansion: str
    scoring: str
    identification: str
    negative_facts: str
    backend: str
    code_version: str
    start_time: str
    end_time: str
    plan_time_s: float
    run_time_s: float
    total_time_s: float
    ticks: int
    distance_cm: int
    observations: int                           # (item, location) sightings held at the end
    planning_sessions: int
    no_plan_runs: int
    plan_runs: int
    result: str                                 # success | failure
    last_plan: tuple[tuple[str, tuple[str, ...]], ...]
    capped_depths: int
    record: str | None = None                   # the game-traffic record, relative to the results directory
    runs: tuple[RunEntry, ...] = field(default=())

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data (tuples as lists)."""
        return _plain(dataclasses.asdict(self))


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def comparable(row: dict[str, Any]) -> dict[str, Any]:
    """A row without its wall-clock fields: what must be equal between two runs of one trial."""
    return {k: v for k, v in row.items() if k not in WALL_CLOCK_FIELDS}
