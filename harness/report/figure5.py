"""Figure 5: success rate (%) by map complexity, a bar per construal method, as the paper draws it.

One panel per condition (and the paper's, when comparing), on the same axes, so they read side by
side. Bars carry their value and, for ours, a whisker over the rate's 95 % interval; the legend
carries each method's overall success rate, as the paper's does ("None (56.03)").
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from harness.report.axes import colour, construals, label, maps


def plot_figure5(panels: Mapping[str, pd.DataFrame], overall: Mapping[str, Mapping[str, float]],
                 names: Mapping[str, str], out: Path, differences: Mapping[str, pd.DataFrame] | None = None) -> Path:
    """``panels``: title -> success % per construal (rows) and map (columns); ``overall``: title ->
    construal -> overall success %; ``names``: how to print each construal. ``differences``
    (title -> the same shape, ours minus the paper's) adds a row of difference panels, each
    under the panel of the same title."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    differences = differences or {}
    n_rows = 2 if differences else 1
    fig, axes = plt.subplots(n_rows, len(panels), figsize=(6.4 * len(panels), 4.6 * n_rows), squeeze=False)
    for ax, (title, rates) in zip(axes[0], panels.items()):
        draw_bars(ax, rates, names, overall.get(title, {}))
        ax.set_ylim(0, 118)
        ax.set_yticks(range(0, 101, 20))
        ax.set_ylabel("Trial Success Rate (%)")
        ax.set_title(title)
    if differences:
        for ax, title in zip(axes[1], panels):
            if title not in differences:
                ax.axis("off")
                continue
            draw_bars(ax, differences[title], names, {})
            ax.axhline(0, color="grey", lw=0.8)
            ax.set_ylim(-100, 100)
            ax.set_ylabel("Difference (percentage points)")
            ax.set_title(f"{title} minus the paper")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def draw_bars(ax, rates: pd.DataFrame, names: Mapping[str, str], overall: Mapping[str, float]) -> None:
    """One group of bars per map, one bar per construal (however many), each labelled with its value;
    the paper's bar colours (none black, direct red, similarity blue, clustering green) are theirs in
    the construal registry."""
    methods = construals(rates.index)
    columns = maps()
    width = 0.8 / max(1, len(methods))
    x = np.arange(len(columns))
    for k, construal in enumerate(methods):
        values = np.array([rates.at[construal, m] if m in rates.columns else np.nan for m in columns],
                          dtype=float)
        rate = overall.get(construal, np.nan)
        legend = label(construal, names).title() + (f" ({rate:.2f})" if np.isfinite(rate) else "")
        low, high = (np.array([rates.at[construal, f"{m}_{end}"] if f"{m}_{end}" in rates.columns else np.nan
                               for m in columns], dtype=float) for end in ("lo", "hi"))
        errors = np.nan_to_num(np.vstack([values - low, high - values]))    # the 95 % interval, where known
        offset = (k - (len(methods) - 1) / 2) * width
        bars = ax.bar(x + offset, np.nan_to_num(values), width, color=colour(construal, methods), label=legend,
                      yerr=errors, error_kw={"ecolor": "grey", "elinewidth": 0.8, "capsize": 2})
        for bar, v, top in zip(bars, values, np.fmax(values, high)):
            if np.isfinite(v):
                ax.text(bar.get_x() + bar.get_width() / 2, top + (1 if v >= 0 else -1), f"{v:.1f}", ha="center",
                        va="bottom" if v >= 0 else "top", fontsize=7, fontweight="bold")
    ax.set_xticks(x, [m.title() for m in columns])
    ax.set_xlabel("Map Complexity")
    ax.legend(loc="upper center", ncol=2, fontsize=8)
