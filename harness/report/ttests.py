"""Welch's t-tests of trial success (0/1 per trial) between construal methods (pure).

Each method against ``none``, then each pair of methods, in the paper's order. ``t`` is the
second method's mean minus the first's over their standard error (positive: the second succeeds
more often); ``df`` the Welch-Satterthwaite degrees of freedom; ``p`` two-sided. A pair with
fewer than two trials on a side, or no variance on either side, gets NaN.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pandas as pd
from scipy import stats

from harness.report.axes import baseline, construals


def construal_pairs(present: set[str]) -> list[tuple[str, str]]:
    """none (the baseline) vs each method, then the methods against each other, as the paper lists them."""
    base = baseline()
    methods = [c for c in construals(present) if c != base]
    against_none = [(base, m) for m in methods] if base in present else []
    return against_none + list(combinations(methods, 2))


def welch_success_tests(rows: pd.DataFrame) -> pd.DataFrame:
    """One row per pair (index a, b): trials and success % of each side, t, df, p."""
    success = (rows["result"] == "success").astype(float)
    records = []
    for a, b in construal_pairs(set(rows["construal"])):
        xa = success[rows["construal"] == a].to_numpy()
        xb = success[rows["construal"] == b].to_numpy()
        t = df = p = np.nan
        if len(xa) > 1 and len(xb) > 1 and (xa.var() > 0 or xb.var() > 0):
            res = stats.ttest_ind(xb, xa, equal_var=False)
            t, df, p = float(res.statistic), float(res.df), float(res.pvalue)
        records.append({"a": a, "b": b, "n_a": len(xa), "n_b": len(xb),
                        "success_a": 100.0 * xa.mean(), "success_b": 100.0 * xb.mean(),
                        "t": t, "df": df, "p": p})
    return pd.DataFrame(records, columns=["a", "b", "n_a", "n_b", "success_a", "success_b", "t", "df", "p"]
                        ).set_index(["a", "b"])


def paper_style(t: float, df: float, p: float) -> str:
    """The paper's notation, e.g. ``t(377)=2.7355, p=0.01`` (p below 0.005 in scientific notation,
    not as 0.00); ``n/a`` when undefined."""
    if not np.isfinite(t):
        return "n/a"
    return f"t({df:.0f})={t:.4f}, p={p:.2f}" if p >= 0.005 else f"t({df:.0f})={t:.4f}, p={p:.1e}"
