"""The report's numbers from hand-made rows, without a store: Figure 5's table in the paper's
order, the per-value summaries, Welch's t-tests and their notation in the paper's style."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from harness.report.tables import success_by_map_and_construal, summary_by, wilson_interval
from harness.report.ttests import construal_pairs, paper_style, welch_success_tests
from results_store import trial_row


def rows(spec: list[tuple[str, str, list[bool]]], **fields) -> pd.DataFrame:
    """(construal, map, successes...) -> one row per trial."""
    out = [trial_row("cake", c, m, i, s, **fields) for c, m, results in spec for i, s in enumerate(results)]
    return pd.DataFrame(out)


def test_figure5s_values_are_in_the_papers_order_with_the_drop_from_low_to_high():
    table = success_by_map_and_construal(rows([
        ("similarity", "high", [True, False]), ("similarity", "low", [True, True]),
        ("clustering", "low", [False, False]), ("clustering", "high", [True, True]),
        ("none", "low", [True, False, False, False]), ("none", "high", [False])]))
    assert list(table.index) == ["none", "similarity", "clustering"]
    assert list(table.columns) == ["low", "medium", "high", "drop", "low_lo", "low_hi", "medium_lo", "medium_hi",
                                   "high_lo", "high_hi"] and table.columns.name is None
    assert table.loc["none", "low"] == 25.0 and table.loc["similarity", "high"] == 50.0
    assert math.isnan(table.loc["none", "medium"])
    assert list(table["drop"]) == [-25.0, -50.0, 100.0]
    # each rate's 95 % interval is the Wilson interval of its own successes and trials
    assert (table.loc["none", "low_lo"], table.loc["none", "low_hi"]) == wilson_interval(1, 4)
    assert (table.loc["clustering", "high_lo"], table.loc["clustering", "high_hi"]) == wilson_interval(2, 2)
    assert table.loc["none", "low_lo"] < 25.0 < table.loc["none", "low_hi"]
    assert math.isnan(table.loc["none", "medium_lo"]) and math.isnan(table.loc["none", "medium_hi"])


def test_a_summary_keeps_the_given_order_and_names_its_index():
    table = summary_by(rows([("direct", "low", [True, False]), ("none", "low", [True])], distance_cm=20_000),
                       "construal", ("none", "direct", "clustering"), ("distance",))
    assert table.index.name == "construal" and list(table.index) == ["none", "direct"]
    assert list(table["trials"]) == [1, 2] and list(table["successes"]) == [1, 1]
    assert list(table["success_pct"]) == [100.0, 50.0]
    assert list(table["distance_mean"]) == [2.0, 2.0] and table["distance_sd"].isna().all()   # one success each


def test_pairs_are_none_against_each_method_then_the_methods_in_the_papers_order():
    assert construal_pairs({"clustering", "none", "direct", "similarity"}) == [
        ("none", "direct"), ("none", "similarity"), ("none", "clustering"),
        ("direct", "similarity"), ("direct", "clustering"), ("similarity", "clustering")]
    assert construal_pairs({"similarity", "direct"}) == [("direct", "similarity")]


def test_welch_tests_by_hand_and_where_they_are_undefined():
    table = welch_success_tests(rows([
        ("none", "low", [True, False, False, False]), ("direct", "low", [True, True, True, True]),
        ("similarity", "low", [True]), ("clustering", "low", [False, False, False])]))
    assert list(table.columns) == ["n_a", "n_b", "success_a", "success_b", "t", "df", "p"]
    direct = table.loc[("none", "direct")]
    # none 1/4, direct 4/4: only none varies (var 0.1875, n 4): t = 0.75 / sqrt(0.25 / 4) = 3, df = 3
    assert (direct["n_a"], direct["n_b"], direct["success_a"], direct["success_b"]) == (4, 4, 25.0, 100.0)
    assert direct["t"] == pytest.approx(3.0) and direct["df"] == pytest.approx(3.0)
    assert direct["p"] == pytest.approx(0.0577, abs=1e-4)
    assert table.loc[("none", "clustering"), "t"] == pytest.approx(-1.0)       # the second side lower: negative
    assert np.isnan(table.loc[("none", "similarity"), "t"])                   # one trial on a side
    assert np.isnan(table.loc[("direct", "clustering"), "p"])                 # no variance on either side
    assert table.loc[("direct", "clustering"), "n_b"] == 3


@pytest.mark.parametrize("t, df, p, text", [
    (2.7355, 377.2, 0.0071, "t(377)=2.7355, p=0.01"),
    (-3.0, 3.0, 0.005, "t(3)=-3.0000, p=0.01"),
    (5.0, 100.0, 0.0049, "t(100)=5.0000, p=4.9e-03"),
    (float("nan"), float("nan"), float("nan"), "n/a"),
])
def test_the_papers_notation(t, df, p, text):
    assert paper_style(t, df, p) == text


# ----------------------------------------------------------------------------- Figure 5, drawn

def figure5_rates() -> pd.DataFrame:
    return pd.DataFrame({"low": [50.0, 75.0], "medium": [25.0, np.nan], "high": [0.0, 100.0]},
                        index=["none", "clustering"])


def test_bars_are_the_values_in_the_papers_places_labels_and_colours():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from harness.registry import CONSTRUAL_METHODS
    from harness.report.figure5 import draw_bars

    fig, ax = plt.subplots()
    draw_bars(ax, figure5_rates(), {"none": "none", "clustering": "clustering"}, {"none": 25.0})
    none, clustering = (c for c in ax.containers if isinstance(c, matplotlib.container.BarContainer))
    assert [b.get_height() for b in none] == [50.0, 25.0, 0.0]
    assert [b.get_height() for b in clustering] == [75.0, 0.0, 100.0]      # a map not run: no bar height
    width = 0.8 / 2                                                        # two methods, two bars a map
    assert [round(b.get_x() + b.get_width() / 2, 6) for b in none] == [round(x - 0.5 * width, 6) for x in range(3)]
    assert [round(b.get_x() + b.get_width() / 2, 6) for b in clustering] == [round(x + 0.5 * width, 6)
                                                                            for x in range(3)]
    assert none[0].get_width() == pytest.approx(width)
    assert matplotlib.colors.to_hex(none[0].get_facecolor()) == matplotlib.colors.to_hex("black")
    assert matplotlib.colors.to_hex(clustering[0].get_facecolor()) == CONSTRUAL_METHODS.get("clustering").colour
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["None (25.00)", "Clustering"]
    labels = sorted((round(t.get_position()[1], 3), t.get_text()) for t in ax.texts)
    assert labels == [(1.0, "0.0"), (26.0, "25.0"), (51.0, "50.0"), (76.0, "75.0"), (101.0, "100.0")]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["Low", "Medium", "High"]
    assert ax.get_xlabel() == "Map Complexity"
    plt.close(fig)


def test_a_negative_difference_is_labelled_below_its_bar():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from harness.report.figure5 import draw_bars

    fig, ax = plt.subplots()
    draw_bars(ax, pd.DataFrame({"low": [-10.0], "medium": [5.0], "high": [0.0]}, index=["direct"]), {}, {})
    texts = {t.get_text(): (t.get_position()[1], t.get_verticalalignment()) for t in ax.texts}
    assert texts["-10.0"] == (-11.0, "top") and texts["5.0"] == (6.0, "bottom")
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["Direct Retrieval"]   # its registered label
    plt.close(fig)


def test_the_figure_has_a_panel_per_condition_and_a_row_of_differences_when_compared(tmp_path):
    from harness.report.figure5 import plot_figure5

    def size(path):
        data = path.read_bytes()
        return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")

    names = {"none": "none", "clustering": "clustering"}
    one = plot_figure5({"ours": figure5_rates()}, {"ours": {"none": 25.0}}, names, tmp_path / "a" / "one.png")
    assert one.read_bytes()[:4] == b"\x89PNG" and size(one) == (round(6.4 * 120), round(4.6 * 120))
    two = plot_figure5({"ours": figure5_rates(), "paper": figure5_rates()}, {}, names, tmp_path / "two.png",
                       differences={"ours": figure5_rates() - 10.0})
    assert size(two) == (2 * size(one)[0], 2 * size(one)[1])


def test_figure5_draws_a_bar_per_method_however_many_centred_on_each_map():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from harness.report.figure5 import draw_bars

    methods = ["none", "direct", "similarity", "clustering", "not_registered_here"]
    rates = pd.DataFrame({"low": [10.0, 20, 30, 40, 50], "medium": [1.0, 2, 3, 4, 5], "high": [5.0, 4, 3, 2, 1]},
                         index=list(reversed(methods)))           # the registry's order, not the frame's
    fig, ax = plt.subplots()
    draw_bars(ax, rates, {}, {})
    bars = [c for c in ax.containers if isinstance(c, matplotlib.container.BarContainer)]
    assert len(bars) == 5
    width = 0.8 / 5
    centres = [[round(b.get_x() + b.get_width() / 2, 6) for b in c] for c in bars]
    assert centres == [[round(x + (k - 2) * width, 6) for x in range(3)] for k in range(5)]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["None", "Direct Retrieval", "Similarity",
                                                                   "Clustering", "Not_Registered_Here"]
    assert [b[0].get_height() for b in bars] == [50.0, 40.0, 30.0, 20.0, 10.0]
    assert len({matplotlib.colors.to_hex(c[0].get_facecolor()) for c in bars}) == 5
    plt.close(fig)
