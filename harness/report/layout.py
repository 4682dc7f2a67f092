"""Several conditions (and the paper) side by side: one table with a column per condition.

A table is described by its measures (:class:`Measure`); :func:`side_by_side` lays the
per-condition tables out as one numeric table (for CSV) and one of formatted cells (for
Markdown), with the paper's column and ``Δ`` (ours minus the paper's) when the paper is given.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import reduce

import numpy as np
import pandas as pd

PAPER = "published"  # the column label of the paper's numbers (a condition may well be named "paper")


@dataclass(frozen=True)
class Measure:
    title: str              # the column heading, as the paper prints it
    mean: str               # the table column holding the value (or mean)
    sd: str | None = None   # and its standard deviation, shown as "mean ± sd"
    decimals: int = 2
    compare: bool = True    # the paper has this column: show it and the difference
    shared: bool = False    # the same for every condition (data carried along): one column
    interval: tuple[str, str] | None = None   # the columns of its 95 % interval, shown as "value [lo, hi]"


def cell(mean: float, sd: float | None, decimals: int, interval: tuple[float, float] | None = None) -> str:
    if not np.isfinite(mean):
        return "n/a"
    text = f"{mean:.{decimals}f}"
    if sd is not None:
        text += f" ± {sd:.{decimals}f}" if np.isfinite(sd) else " ± n/a"
    if interval is not None and all(np.isfinite(interval)):
        text += f" [{interval[0]:.1f}, {interval[1]:.1f}]"
    return text


def delta_cell(diff: float, decimals: int) -> str:
    return f"{diff:+.{decimals}f}" if np.isfinite(diff) else "n/a"


def row_order(frames: Sequence[pd.DataFrame], order: Sequence) -> list:
    """The union of the frames' rows: those named in ``order`` first, in its order, then the
    others in order of first appearance."""
    seen = list(dict.fromkeys(i for f in frames for i in f.index))
    return [i for i in order if i in seen] + [i for i in seen if i not in order]


def side_by_side(tables: Mapping[str, pd.DataFrame], measures: Sequence[Measure],
                 paper: pd.DataFrame | None = None, order: Sequence = ()) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(numeric, formatted): rows are the union of the tables' rows (and the paper's, see
    :func:`row_order`); a column per measure and condition, suffixed ``[label]`` when there is
    more than one source of numbers."""
    sources = list(tables) + ([PAPER] if paper is not None else [])
    index = row_order([*tables.values(), *([paper] if paper is not None else [])], order)
    aligned = {label: t.reindex(index) for label, t in tables.items()}
    if paper is not None:
        aligned[PAPER] = paper.reindex(index)

    def suffix(label: str) -> str:
        return f" [{label}]" if len(sources) > 1 else ""

    def column(m: Measure, label: str, name: str | None) -> pd.Series | None:
        if name is None:
            return None
        if m.shared:  # the first source that has a value
            found = [aligned[k][name] for k in aligned if name in aligned[k]]
            return reduce(pd.Series.combine_first, found) if found else pd.Series(np.nan, index=index)
        t = aligned[label]
        return t[name] if name in t else pd.Series(np.nan, index=index)

    numeric, formatted = pd.DataFrame(index=index), pd.DataFrame(index=index)
    for m in measures:
        labels = [next(iter(tables))] if m.shared else list(tables)
        if m.compare and paper is not None:
            labels.append(PAPER)
        for label in labels:
            mean, sd = column(m, label, m.mean), column(m, label, m.sd)
            name = "" if m.shared else suffix(label)
            numeric[m.mean + name] = mean
            if m.sd:
                numeric[m.sd + name] = sd
            sds = sd if sd is not None else [None] * len(mean)
            bounds = [None] * len(mean)
            if m.interval and label != PAPER:       # the paper printed no intervals
                lo, hi = (column(m, label, c) for c in m.interval)
                numeric[m.interval[0] + name], numeric[m.interval[1] + name] = lo, hi
                bounds = list(zip(lo, hi))
            formatted[m.title + name] = [cell(v, s, m.decimals, b) for v, s, b in zip(mean, sds, bounds)]
        if m.compare and paper is not None:
            for label in tables:
                diff = column(m, label, m.mean) - column(m, PAPER, m.mean)
                numeric[f"delta_{m.mean}{suffix(label)}"] = diff
                formatted[f"Δ {m.title}{suffix(label)}"] = [delta_cell(d, m.decimals) for d in diff]
    return numeric, formatted
