"""The report's numbers from hand-made rows, without a store: Figure 5's table in the paper's
order, the per-value summaries, Welch's t-tests and their notation in the paper's style."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from harness.report.tables import success_by_map_and_construal, summary_by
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
    assert list(table.columns) == ["low", "medium", "high", "drop"] and table.columns.name is None
    assert table.loc["none", "low"] == 25.0 and table.loc["similarity", "high"] == 50.0
    assert math.isnan(table.loc["none", "medium"])
    assert list(table["drop"]) == [-25.0, -50.0, 100.0]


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
