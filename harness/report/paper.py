"""The paper's published numbers (``clt_world/data/paper_results.yaml``), in the shapes our tables have.

So that comparing is column by column: the same index (truth.xlsx task names, map and
construal names) and the same column names as :mod:`harness.report.tables` and
:mod:`harness.report.ttests` produce, NaN where the paper prints nothing.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from clt_world import DataError
from clt_world.files import load_data
from harness.registry import CONSTRUAL_METHODS, MAPS

PAPER_FILE = "paper_results.yaml"


@dataclass(frozen=True)
class PaperResults:
    tasks: pd.DataFrame          # Table 2, index task
    maps: pd.DataFrame           # Table 3, index map
    construals: pd.DataFrame     # Table 4, index construal
    ttests: pd.DataFrame         # index (a, b): t, df, p
    figure5: pd.DataFrame        # index construal; low, medium, high, drop
    task_names: dict[str, str]   # truth.xlsx name -> the paper's
    construal_names: dict[str, str]

    @property
    def task_order(self) -> list[str]:
        return list(self.tasks.index)

    @property
    def survey_agreement(self) -> dict[str, float]:
        return self.tasks["survey_agreement"].to_dict()


@lru_cache(maxsize=1)
def paper_results() -> PaperResults:
    data, path = load_data(PAPER_FILE, ("tasks", "maps", "construals", "ttests", "figure5"))
    where = Where(path)
    tasks = pd.DataFrame([{
        "task": where.text(r, "task", "tasks", i), "success_pct": where.number(r, "success", "tasks", i),
        **where.mean_sd(r, "distance", "tasks", i),
        "survey_agreement": where.number(r, "survey_agreement", "tasks", i)} for i, r in enumerate(data["tasks"])])
    maps = pd.DataFrame([{
        "map": where.choice(r, "map", MAPS.names(), "maps", i), "success_pct": where.number(r, "success", "maps", i),
        **where.mean_sd(r, "distance", "maps", i)} for i, r in enumerate(data["maps"])])
    construals = pd.DataFrame([{
        "construal": where.choice(r, "construal", CONSTRUAL_METHODS.names(), "construals", i),
        "success_pct": where.number(r, "success", "construals", i),
        **where.mean_sd(r, "plan_time", "construals", i), **where.mean_sd(r, "distance", "construals", i)}
        for i, r in enumerate(data["construals"])])
    for part in ("mean", "sd"):      # the paper printed minutes; our tables show seconds
        construals[f"plan_time_s_{part}"] = 60.0 * construals.pop(f"plan_time_{part}")
    ttests = pd.DataFrame([{
        "a": where.choice(r, "a", CONSTRUAL_METHODS.names(), "ttests", i),
        "b": where.choice(r, "b", CONSTRUAL_METHODS.names(), "ttests", i),
        "t": where.number(r, "t", "ttests", i), "df": where.number(r, "df", "ttests", i),
        "p": where.number(r, "p", "ttests", i)} for i, r in enumerate(data["ttests"])])
    paper_maps = MAPS.builtins()           # the paper's grid: the built-in maps and methods
    figure5 = pd.DataFrame({c: {m: where.number(data["figure5"].get(c, {}), m, f"figure5.{c}", None)
                                for m in paper_maps} for c in CONSTRUAL_METHODS.builtins()}).T
    figure5["drop"] = figure5[paper_maps[-1]] - figure5[paper_maps[0]]
    return PaperResults(
        tasks=tasks.set_index("task"), maps=maps.set_index("map"), construals=construals.set_index("construal"),
        ttests=ttests.set_index(["a", "b"]), figure5=figure5,
        task_names={r["task"]: str(r.get("paper_name", r["task"])) for r in data["tasks"]},
        construal_names={r["construal"]: str(r.get("paper_name", r["construal"])) for r in data["construals"]})


@dataclass(frozen=True)
class Where:
    """Reads one field of an entry of the data file; errors name the file, entry and field."""
    path: Path

    def field(self, entry: Any, key: str, section: str, i: int | None) -> tuple[Any, str]:
        at = f"{section}[{i}]" if i is not None else section
        if not isinstance(entry, dict) or key not in entry:
            raise DataError(f"{self.path}: {at}: missing {key!r}")
        return entry[key], f"{self.path}: {at}.{key}"

    def number(self, entry: Any, key: str, section: str, i: int | None) -> float:
        value, at = self.field(entry, key, section, i)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise DataError(f"{at}: {value!r} should be a number")
        return float(value)

    def text(self, entry: Any, key: str, section: str, i: int | None) -> str:
        value, at = self.field(entry, key, section, i)
        if not isinstance(value, str):
            raise DataError(f"{at}: {value!r} should be a name")
        return value

    def choice(self, entry: Any, key: str, choices: tuple[str, ...], section: str, i: int | None) -> str:
        value = self.text(entry, key, section, i)
        if value not in choices:
            raise DataError(f"{self.path}: {section}[{i}].{key}: {value!r} should be one of {', '.join(choices)}")
        return value

    def mean_sd(self, entry: Any, key: str, section: str, i: int | None) -> dict[str, float]:
        """``[mean, sd]`` (or null: the paper prints n/a) as ``{key}_mean`` and ``{key}_sd``."""
        value, at = self.field(entry, key, section, i)
        if value is None:
            return {f"{key}_mean": np.nan, f"{key}_sd": np.nan}
        if not (isinstance(value, list) and len(value) == 2
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
            raise DataError(f"{at}: {value!r} should be [mean, sd] or null")
        return {f"{key}_mean": float(value[0]), f"{key}_sd": float(value[1])}
