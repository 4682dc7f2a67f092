"""Our trial rows under the authors' own results columns (their ``main.py``), as an ``.xlsx``,
so an analysis written for their results file reads ours.

Their conventions: ``iTask`` the task's truth.xlsx name; ``iAbs`` 0 direct, 1 similarity,
2 clustering, empty for none; ``iSet`` 0/1/2 for low/medium/high; times in minutes; ``tMC``
game ticks; ``dMC`` centimetres; ``result`` 1 success, -1 failure; ``lastPlan`` the Python text
of a list of (location, [items]) pairs; ``iTrial`` numbers the trials in their loop's order
(task, then iAbs 0, 1, 2, none, then iSet, plans per re-plan and seed). One sheet per condition,
and a ``conditions`` sheet saying which sheet is which.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from datetime import datetime
from pathlib import Path

import pandas as pd

from harness.construal.methods import authors_loop_order
from harness.registry import CONSTRUAL_METHODS, MAPS
from harness.report.conditions import Condition

AUTHORS_COLUMNS = ("iTrial", "iTask", "iAbs", "iSet", "iPPR", "iSeed", "tsStart", "tsEnd", "tPlan", "tRun",
                   "tTotal", "tMC", "dMC", "nObs", "nPS", "nRunNP", "nRun", "result", "lastPlan")


def abstraction(method: str) -> int | None:
    """A method's ``iAbs`` (its registered ``authors_abstraction``): None, an empty cell, for none, a
    plugin's method and one not registered here."""
    return CONSTRUAL_METHODS.get(method).authors_abstraction if method in CONSTRUAL_METHODS else None


def loop_order(methods: Sequence[str]) -> dict[str, int]:
    """Each method's place in their loop (abstractions 0, 1, 2, none, then the others)."""
    order = authors_loop_order()
    extra = sorted(set(methods) - set(order))
    return {**order, **{m: len(order) + k for k, m in enumerate(extra)}}


def authors_time(iso: str) -> str:
    """Their ``%Y-%m-%d %H:%M:%S`` (our ISO 8601 UTC time, to the second)."""
    return datetime.fromisoformat(iso.replace("Z", "+00:00")).strftime("%Y-%m-%d %H:%M:%S")


def authors_plan(last_plan: list) -> str:
    return repr([(location, list(items)) for location, items in last_plan])


def authors_rows(rows: pd.DataFrame, task_order: Sequence[str]) -> pd.DataFrame:
    """``rows`` (one condition) as the authors' results table, in their loop's order."""
    tasks = list(task_order) + sorted(set(rows["task"]) - set(task_order))
    map_sets = {m: MAPS.get(m).set if m in MAPS else len(MAPS) for m in set(rows["map"])}
    ordered = rows.assign(
        _task=rows["task"].map(tasks.index), _abs=rows["construal"].map(loop_order(list(rows["construal"]))),
        _set=rows["map"].map(map_sets)).sort_values(["_task", "_abs", "_set", "plans_per_replan", "seed"])
    return pd.DataFrame({
        "iTrial": range(len(ordered)),
        "iTask": ordered["task"].to_numpy(),
        "iAbs": pd.Series([abstraction(c) for c in ordered["construal"]], dtype=object),  # None: an empty cell
        "iSet": ordered["_set"].to_numpy(),
        "iPPR": ordered["plans_per_replan"].to_numpy(),
        "iSeed": ordered["seed"].to_numpy(),
        "tsStart": [authors_time(t) for t in ordered["start_time"]],
        "tsEnd": [authors_time(t) for t in ordered["end_time"]],
        "tPlan": ordered["plan_time_s"].to_numpy() / 60.0,
        "tRun": ordered["run_time_s"].to_numpy() / 60.0,
        "tTotal": ordered["total_time_s"].to_numpy() / 60.0,
        "tMC": ordered["ticks"].to_numpy(),
        "dMC": ordered["distance_cm"].to_numpy(),
        "nObs": ordered["observations"].to_numpy(),
        "nPS": ordered["planning_sessions"].to_numpy(),
        "nRunNP": ordered["no_plan_runs"].to_numpy(),
        "nRun": ordered["plan_runs"].to_numpy(),
        "result": [1 if r == "success" else -1 for r in ordered["result"]],
        "lastPlan": [authors_plan(p) for p in ordered["last_plan"]],
    }, columns=list(AUTHORS_COLUMNS))


def sheet_names(labels: Sequence[str]) -> dict[str, str]:
    """Excel sheet names (at most 31 characters, none of ``[]:*?/\\``), distinct, per label."""
    names: dict[str, str] = {}
    for label in labels:
        base = re.sub(r"[\[\]:*?/\\]", "_", label)[:28] or "trials"
        name, k = base, 2
        while name.lower() in {n.lower() for n in names.values()} or name.lower() == "conditions":
            name, k = f"{base[:27]}~{k}", k + 1
        names[label] = name
    return names


def write_authors_xlsx(per_condition: Mapping[str, pd.DataFrame], conditions: Sequence[Condition],
                       task_order: Sequence[str], out: Path) -> Path:
    sheets = sheet_names(list(per_condition))
    about = pd.DataFrame([{"sheet": sheets[c.label], "condition": c.name, "config_hash": c.config_hash,
                           "results": c.source, "trials": c.trials} for c in conditions])
    with pd.ExcelWriter(out, engine="openpyxl") as writer:
        for label, rows in per_condition.items():
            authors_rows(rows, task_order).to_excel(writer, sheet_name=sheets[label], index=False)
        about.to_excel(writer, sheet_name="conditions", index=False)
    return out
