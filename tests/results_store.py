"""Hand-made results stores for report tests: trial rows with chosen numbers, written to
``results.sqlite`` by the store's schema (table ``trials``) as earlier versions wrote it (WAL mode,
no table ``conditions``)."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

from harness.experiment.row import TrialRow
from harness.experiment.store import TRIALS_SCHEMA, trial_key


def trial_row(task: str, construal: str, map_name: str, seed: int, success: bool, *, distance_cm: int = 100_000,
              plan_time_s: float = 0.0, condition: str = "hand", config_hash: str = "a" * 64, **fields) -> dict:
    """A trial row as the trial loop writes it (:class:`TrialRow`), with the numbers the report
    reads given as arguments; ``fields`` overrides any other field."""
    values = dict(
        trial_id=f"{config_hash[:12]}/{task}/{construal}/{map_name}/{seed}", task=task, construal=construal,
        map=map_name, seed=seed, plans_per_replan=1, condition=condition, config_hash=config_hash,
        vector_source="glove-6B-50d (stand-in)", motion="teleport", route="listed", expansion="authors",
        scoring="authors", identification="type", negative_facts="authors", backend="mock",
        code_version="0.1.0 test", start_time="2026-12-15T20:00:00+00:00", end_time="2026-12-15T20:01:30+00:00",
        plan_time_s=plan_time_s, run_time_s=60.0, total_time_s=plan_time_s + 60.0, ticks=1200,
        distance_cm=distance_cm, observations=7, planning_sessions=2, no_plan_runs=0, plan_runs=2,
        result="success" if success else "failure", last_plan=(("house", (task,)),), capped_depths=0)
    values.update(fields)
    return TrialRow(**values).to_dict()


def write_store(directory: Path, rows: list[dict], errors: list[dict] = ()) -> Path:
    """``directory/results.sqlite`` holding ``rows`` as 'done' and ``errors`` (rows whose trial
    raised) as 'error'."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "results.sqlite"
    con = sqlite3.connect(path)
    con.execute("PRAGMA journal_mode=WAL")
    con.execute(TRIALS_SCHEMA)
    for status, items in (("done", rows), ("error", errors)):
        for r in items:
            key = trial_key(r["config_hash"], r["task"], r["construal"], r["map"], r["seed"])
            con.execute("INSERT INTO trials VALUES (?,?,?,?,?,?,?,?,?,?,?,?)", (
                key, r["config_hash"], r["condition"], r["task"], r["construal"], r["map"], r["seed"], status,
                1, None if status == "done" else "RuntimeError: boom", json.dumps(r) if status == "done" else None,
                "2026-12-15T20:01:30+00:00"))
    con.commit()
    con.close()
    return path
