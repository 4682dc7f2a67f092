"""The paper's Tables 2-4 and Figure 5's values from trial rows (pure: a DataFrame in, tables out).

Units: success in %, with its 95 % Wilson score interval (``success_lo``, ``success_hi``), so a
rate is never read without how sure it is; distance in the paper's "10^5" column unit (mean
``distance_cm`` / 1e4); plan time in seconds (the paper printed minutes, but ours plan in
milliseconds). Distance and plan time are over successful trials only (the paper's starred
columns); standard deviations are sample ones (ddof=1), NaN below two trials.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from harness.report.axes import construals, drop_ends, maps

DISTANCE_UNIT_CM = 1e4  # the paper's "Distance (10^5)" = mean(distance_cm) / 1e4
#: The normal quantile of a two-sided 95 % interval.
Z95 = 1.959963984540054


def wilson_interval(successes: float, trials: float, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a success rate, in %: (NaN, NaN) without trials. Unlike the
    normal approximation it stays inside 0..100 and is honest at 0 % and 100 %."""
    if not trials > 0:
        return (np.nan, np.nan)
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * np.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return (100.0 * max(0.0, centre - half), 100.0 * min(1.0, centre + half))


def trial_measures(rows: pd.DataFrame) -> pd.DataFrame:
    """The per-trial numbers the tables average: success (0/1), distance and plan time in the paper's units."""
    return pd.DataFrame({
        "task": rows["task"], "construal": rows["construal"], "map": rows["map"],
        "success": (rows["result"] == "success").astype(int),
        "distance": rows["distance_cm"].astype(float) / DISTANCE_UNIT_CM,
        "plan_time_s": rows["plan_time_s"].astype(float),
    }, index=rows.index)


def summary_by(rows: pd.DataFrame, key: str, order: Sequence[str], starred: Sequence[str]) -> pd.DataFrame:
    """Per value of ``key`` (in ``order``, absent values left out): trials, successes, success %
    and its 95 % interval, and mean and sd over successful trials of each ``starred`` measure."""
    m = trial_measures(rows)
    out = pd.DataFrame(index=pd.Index([v for v in order if v in set(m[key])], name=key))
    grouped = m.groupby(key)
    out["trials"] = grouped.size()
    out["successes"] = grouped["success"].sum()
    out["success_pct"] = 100.0 * out["successes"] / out["trials"]
    intervals = [wilson_interval(k, n) for k, n in zip(out["successes"], out["trials"])]
    out["success_lo"] = [lo for lo, _ in intervals]
    out["success_hi"] = [hi for _, hi in intervals]
    won = m[m["success"] == 1].groupby(key)
    for measure in starred:
        out[f"{measure}_mean"] = won[measure].mean()
        out[f"{measure}_sd"] = won[measure].std(ddof=1)
    return out


def by_task(rows: pd.DataFrame, task_order: Sequence[str], survey: Mapping[str, float]) -> pd.DataFrame:
    """Table 2: per task, distance* and success, with the survey agreement carried from ``survey``."""
    order = list(task_order) + sorted(set(rows["task"]) - set(task_order))
    table = summary_by(rows, "task", order, ("distance",))
    table["survey_agreement"] = [survey.get(t, np.nan) for t in table.index]
    return table


def by_map(rows: pd.DataFrame) -> pd.DataFrame:
    """Table 3: per map complexity, distance* and success."""
    return summary_by(rows, "map", maps(rows["map"]), ("distance",))


def by_construal(rows: pd.DataFrame) -> pd.DataFrame:
    """Table 4: per construal method, plan time*, distance* and success."""
    return summary_by(rows, "construal", construals(rows["construal"]), ("plan_time_s", "distance"))


def success_by_map_and_construal(rows: pd.DataFrame) -> pd.DataFrame:
    """Figure 5's values: success % per construal (rows) and map (columns, NaN for a map not
    run), each with its 95 % interval (``<map>_lo``, ``<map>_hi``), and ``drop``, the change from
    the least to the most complex map in percentage points (negative when success falls)."""
    m = trial_measures(rows)
    counts = m.pivot_table(index="construal", columns="map", values="success", aggfunc=["sum", "count"])
    columns = maps(m["map"])
    won = counts["sum"].reindex(index=construals(m["construal"]), columns=columns)
    ran = counts["count"].reindex(index=construals(m["construal"]), columns=columns)
    rates = 100.0 * won / ran
    rates.columns.name = None
    low, high = drop_ends(columns) or (columns[0], columns[0])
    rates["drop"] = rates[high] - rates[low]
    for map_name in columns:
        intervals = [wilson_interval(k, n) for k, n in zip(won[map_name], ran[map_name])]
        rates[f"{map_name}_lo"] = [lo for lo, _ in intervals]
        rates[f"{map_name}_hi"] = [hi for _, hi in intervals]
    return rates
