"""``clt report`` on hand-made results stores: tables, t statistics and files worked out by hand."""

from __future__ import annotations

import csv
import hashlib
import math
import sqlite3
import struct
import subprocess
import sys
from fractions import Fraction

import openpyxl
import pytest
from scipy import stats

from harness import PROJECT_ROOT
from harness.config import load_config
from harness.report.build import build_report
from harness.report.paper import paper_results
from harness.report.results import ResultsError
from results_store import trial_row, write_store

S, F = True, False


def hand_rows(condition="hand", config_hash="a" * 64):
    """Thirteen trials with chosen outcomes, distances (cm) and plan times (s):

    none        oak sign low   S 100000, F, F, S 300000       plan 0 s
    none        oak sign high  F, F
    direct      oak sign low   S 200000 60 s, S 200000 120 s, S 500000 180 s, F
    similarity  cake     high  S 400000 30 s, F, S 600000 90 s
    """
    def row(construal, task, map_name, seed, ok, distance_cm=0, plan_time_s=0.0):
        return trial_row(task, construal, map_name, seed, ok, distance_cm=distance_cm, plan_time_s=plan_time_s,
                         condition=condition, config_hash=config_hash)
    return [
        row("none", "oak sign", "low", 0, S, 100_000), row("none", "oak sign", "low", 1, F, 70_000),
        row("none", "oak sign", "low", 2, F, 90_000), row("none", "oak sign", "low", 3, S, 300_000),
        row("none", "oak sign", "high", 0, F, 80_000), row("none", "oak sign", "high", 1, F, 60_000),
        row("direct", "oak sign", "low", 0, S, 200_000, 60.0), row("direct", "oak sign", "low", 1, S, 200_000, 120.0),
        row("direct", "oak sign", "low", 2, S, 500_000, 180.0), row("direct", "oak sign", "low", 3, F, 50_000, 240.0),
        row("similarity", "cake", "high", 0, S, 400_000, 30.0), row("similarity", "cake", "high", 1, F, 10_000, 60.0),
        row("similarity", "cake", "high", 2, S, 600_000, 90.0),
    ]


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return {r[0]: dict(zip(rows[0][1:], r[1:])) for r in rows[1:]}


def number(text):
    return float(text) if text != "" else math.nan


def clt(*args):
    return subprocess.run([sys.executable, "-m", "harness", *map(str, args)], capture_output=True, text=True,
                          cwd=PROJECT_ROOT, timeout=120)


@pytest.fixture()
def store(tmp_path):
    directory = tmp_path / "results"
    write_store(directory, hand_rows(), errors=[trial_row("cake", "none", "low", 9, F, condition="hand")])
    return directory


def test_tables_are_the_hand_computed_ones(store, tmp_path):
    build_report([store], tmp_path / "out")
    t4 = read_csv(tmp_path / "out" / "table4_by_construal.csv")
    assert set(t4) == {"none", "direct", "similarity"}
    # none: 2 of 6; distances of the two successes 10 and 30 (x 10^5 units): mean 20, sd sqrt(200)
    assert number(t4["none"]["success_pct"]) == pytest.approx(100 * 2 / 6)
    assert number(t4["none"]["distance_mean"]) == pytest.approx(20.0)
    assert number(t4["none"]["distance_sd"]) == pytest.approx(math.sqrt(200))
    assert number(t4["none"]["plan_time_s_mean"]) == 0.0
    # direct: 3 of 4; distances 20, 20, 50: mean 30, sd sqrt(300); plan 60, 120, 180 s (the failure's 240 left out)
    assert number(t4["direct"]["success_pct"]) == pytest.approx(75.0)
    assert number(t4["direct"]["distance_mean"]) == pytest.approx(30.0)
    assert number(t4["direct"]["distance_sd"]) == pytest.approx(math.sqrt(300))
    assert number(t4["direct"]["plan_time_s_mean"]) == pytest.approx(120.0)
    assert number(t4["direct"]["plan_time_s_sd"]) == pytest.approx(60.0)
    # similarity: 2 of 3; distances 40, 60; plan 30, 90 s
    assert number(t4["similarity"]["success_pct"]) == pytest.approx(100 * 2 / 3)
    assert number(t4["similarity"]["distance_mean"]) == pytest.approx(50.0)
    assert number(t4["similarity"]["plan_time_s_sd"]) == pytest.approx(math.sqrt(1800))

    t3 = read_csv(tmp_path / "out" / "table3_by_map.csv")
    assert list(t3) == ["low", "high"]
    # low: none 2/4 + direct 3/4 = 5/8; distances 10, 30, 20, 20, 50: mean 26, sd sqrt(920/4)
    assert number(t3["low"]["success_pct"]) == pytest.approx(62.5)
    assert number(t3["low"]["distance_mean"]) == pytest.approx(26.0)
    assert number(t3["low"]["distance_sd"]) == pytest.approx(math.sqrt(230))
    # high: none 0/2 + similarity 2/3 = 2/5
    assert number(t3["high"]["success_pct"]) == pytest.approx(40.0)
    assert number(t3["high"]["trials"]) == 5

    t2 = read_csv(tmp_path / "out" / "table2_by_task.csv")
    assert list(t2) == ["cake", "oak sign"]  # the paper's order: cake is its (2), sign its (7)
    assert number(t2["oak sign"]["success_pct"]) == pytest.approx(50.0)  # 5 of 10
    assert number(t2["oak sign"]["survey_agreement"]) == 44.44  # carried from the paper's Table 2
    assert number(t2["cake"]["survey_agreement"]) == 72.73

    f5 = read_csv(tmp_path / "out" / "figure5_success_by_map.csv")
    assert number(f5["none"]["low"]) == pytest.approx(50.0) and number(f5["none"]["high"]) == 0.0
    assert number(f5["none"]["drop"]) == pytest.approx(-50.0)
    assert math.isnan(number(f5["direct"]["drop"]))  # direct ran on the low map only

    md = (tmp_path / "out" / "report.md").read_text()
    assert "| direct retrieval | 120.000 ± 60.000 | 30.0 ± 17.3 | 75.00 [30.1, 95.4] | 4 |" in md
    assert "| sign (oak sign) |" in md
    assert f"| {store / 'results.sqlite'} | 13 | 1 |" in md  # the error row is counted, not reported
    assert "![Figure 5" in md and (tmp_path / "out" / "figure5.png").stat().st_size > 0


def welch_by_hand(xa, xb):
    """t, df of Welch's test from the formula, in exact fractions where they are exact."""
    def mean_var(x):
        m = Fraction(sum(x), len(x))
        return m, sum((Fraction(v) - m) ** 2 for v in x) / (len(x) - 1)
    (ma, va), (mb, vb) = mean_var(xa), mean_var(xb)
    se2 = va / len(xa) + vb / len(xb)
    df = se2 ** 2 / ((va / len(xa)) ** 2 / (len(xa) - 1) + (vb / len(xb)) ** 2 / (len(xb) - 1))
    return float(mb - ma) / math.sqrt(se2), float(df)


def test_welch_t_tests_are_the_hand_computed_ones(store, tmp_path):
    build_report([store], tmp_path / "out")
    with open(tmp_path / "out" / "ttests_success.csv", newline="") as fh:
        tests = {(r["a"], r["b"]): r for r in csv.DictReader(fh)}
    assert list(tests) == [("none", "direct"), ("none", "similarity"), ("direct", "similarity")]
    none, direct, similarity = [1, 0, 0, 1, 0, 0], [1, 1, 1, 0], [1, 0, 1]
    for (a, b), (xa, xb) in {("none", "direct"): (none, direct), ("none", "similarity"): (none, similarity),
                             ("direct", "similarity"): (direct, similarity)}.items():
        t, df = welch_by_hand(xa, xb)
        assert float(tests[(a, b)]["t"]) == pytest.approx(t, rel=1e-9)
        assert float(tests[(a, b)]["df"]) == pytest.approx(df, rel=1e-9)
        assert float(tests[(a, b)]["p"]) == pytest.approx(2 * stats.t.sf(abs(t), df), rel=1e-9)
    # none vs direct: t = (3/4 - 1/3) / sqrt((4/15)/6 + (1/4)/4), df = 6.74
    t, df = welch_by_hand(none, direct)
    assert t == pytest.approx((3 / 4 - 1 / 3) / math.sqrt(4 / 90 + 1 / 16))
    md = (tmp_path / "out" / "report.md").read_text()
    assert f"| none vs direct retrieval | 33.33 / 75.00 | 6 / 4 | t(7)={t:.4f}, p={2 * stats.t.sf(t, df):.2f} |" in md


def test_conditions_side_by_side(tmp_path):
    first, second = tmp_path / "first", tmp_path / "second"
    write_store(first, hand_rows("paper-like", "a" * 64))
    # the second directory: a different condition, and the same condition name under a second config
    other = [r for r in hand_rows("shortest", "b" * 64) if r["construal"] == "none"]
    for r in other:
        r["result"] = "success"
    again = [r for r in hand_rows("paper-like", "c" * 64) if r["construal"] == "direct"]
    write_store(second, other + again)
    report = build_report([first, second, first / "results.sqlite"], tmp_path / "out")  # the first, twice
    assert [c.label for c in report.conditions] == ["paper-like aaaaaaaa", "shortest", "paper-like cccccccc"]
    t4 = read_csv(tmp_path / "out" / "table4_by_construal.csv")
    assert number(t4["none"]["success_pct [paper-like aaaaaaaa]"]) == pytest.approx(100 * 2 / 6)
    assert number(t4["none"]["trials [paper-like aaaaaaaa]"]) == 6  # read once though given twice
    assert number(t4["none"]["success_pct [shortest]"]) == 100.0
    assert math.isnan(number(t4["none"]["success_pct [paper-like cccccccc]"]))
    assert number(t4["direct"]["success_pct [paper-like cccccccc]"]) == 75.0
    assert "Success Rate (%) [shortest]" in (tmp_path / "out" / "report.md").read_text()
    # the headline: a row per condition and method, each rate with its interval, within 100 columns
    assert "| shortest | none | 100.0 [61.0, 100.0] | 6 |" in report.headline
    assert max(map(len, report.headline.splitlines())) <= 100
    book = openpyxl.load_workbook(tmp_path / "out" / "trials.xlsx", read_only=True)
    assert book.sheetnames == ["paper-like aaaaaaaa", "shortest", "paper-like cccccccc", "conditions"]
    assert book["shortest"].max_row == 1 + 6


def png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_cli_compare_paper_sets_the_papers_numbers_and_differences_beside_ours(tmp_path):
    store = tmp_path / "results"
    write_store(store, hand_rows(condition="paper"))  # named as configs/paper.yaml names its condition
    plain = clt("report", store, "--out", tmp_path / "plain")
    assert plain.returncode == 0, plain.stderr
    out = clt("report", store, "--compare-paper")
    assert out.returncode == 0, out.stderr
    assert f"report written to {store / 'report' / 'report.md'}" in out.stdout  # default: DIR/report
    # Table 4: ours (plan time in seconds, the paper's minutes as seconds), the paper's 56.03 and the
    # difference 33.33 - 56.03; the headline printed: ours with its interval, the paper's, the trials
    assert ("| none | 0.000 ± 0.000 | 0.000 ± 0.000 | +0.000 | 20.0 ± 14.1 | 21.3 ± 17.1 | -1.3 | 33.33 [9.7, 70.0] "
            "| 56.03 | -22.70 | 6 |") in (store / "report" / "report.md").read_text()
    assert "| none | 33.3 [9.7, 70.0] | 56.03 | 6 | 0.000 ± 0.000 | 20.0 ± 14.1 |" in out.stdout
    assert "direct retrieval: 75.0 % vs none 33.3 % (n 4 / 6), t(7)=1.2741, p=0.24" in out.stdout
    t4 = read_csv(store / "report" / "table4_by_construal.csv")
    assert number(t4["clustering"]["success_pct [published]"]) == 70.77
    assert math.isnan(number(t4["clustering"]["success_pct [paper]"]))
    assert number(t4["direct"]["delta_success_pct [paper]"]) == pytest.approx(75.0 - 70.93)
    f5 = read_csv(store / "report" / "figure5_success_by_map.csv")
    assert number(f5["none"]["delta_drop [paper]"]) == pytest.approx(-50.0 - (45.5 - 64.0))
    md = (store / "report" / "report.md").read_text()
    assert "| none vs direct retrieval |" in md and "t(377)=2.7355, p=0.01" in md
    assert "| stained glass (orange stained glass) | n/a | 20.7 ± 15.9 | n/a | 40.00 |" in md
    # the figure: our panel and the paper's side by side, the difference panel under ours
    plain_w, plain_h = png_size(tmp_path / "plain" / "figure5.png")
    w, h = png_size(store / "report" / "figure5.png")
    assert w == 2 * plain_w and h == 2 * plain_h


def test_xlsx_has_the_authors_columns_and_conventions(store, tmp_path):
    build_report([store], tmp_path / "out")
    sheet = openpyxl.load_workbook(tmp_path / "out" / "trials.xlsx")["hand"]
    rows = list(sheet.iter_rows(values_only=True))
    assert list(rows[0]) == ["iTrial", "iTask", "iAbs", "iSet", "iPPR", "iSeed", "tsStart", "tsEnd", "tPlan",
                             "tRun", "tTotal", "tMC", "dMC", "nObs", "nPS", "nRunNP", "nRun", "result", "lastPlan"]
    table = [dict(zip(rows[0], r)) for r in rows[1:]]
    assert len(table) == 13
    # the authors' loop order: task (in the paper's order: cake is its (2), sign its (7)), then iAbs 0, 1, 2, none
    assert [(r["iTask"], r["iAbs"], r["iSet"], r["iSeed"]) for r in table[:4]] == [
        ("cake", 1, 2, 0), ("cake", 1, 2, 1), ("cake", 1, 2, 2), ("oak sign", 0, 0, 0)]
    assert [r["iTrial"] for r in table] == list(range(13))
    direct_fail = next(r for r in table if r["iAbs"] == 0 and r["iSeed"] == 3)
    assert direct_fail["result"] == -1 and direct_fail["tPlan"] == pytest.approx(4.0)
    assert direct_fail["dMC"] == 50_000 and direct_fail["tMC"] == 1200
    assert direct_fail["tsStart"] == "2026-12-15 20:00:00"
    assert direct_fail["lastPlan"] == "[('house', ['oak sign'])]"
    none_rows = [r for r in table if r["iTask"] == "oak sign" and r["iAbs"] is None]
    assert len(none_rows) == 6 and [r["result"] for r in none_rows[:4]] == [1, -1, -1, 1]


def test_the_store_is_read_not_written(store, tmp_path):
    path = store / "results.sqlite"
    before = hashlib.sha256(path.read_bytes()).hexdigest()
    build_report([store], tmp_path / "out")
    assert hashlib.sha256(path.read_bytes()).hexdigest() == before


def corrupt(kind, directory):
    directory.mkdir(parents=True)
    path = directory / "results.sqlite"
    if kind == "text":
        path.write_text("iTrial,iTask\n0,cake\n")
        return "not a results store, or a damaged one (file is not a database)"     # the sweep's words too
    con = sqlite3.connect(path)
    if kind == "foreign":
        con.execute("CREATE TABLE runs (id INTEGER)")
        con.commit()
        return "not a results store of this harness (it holds tables runs)"
    con.close()
    row = trial_row("cake", "none", "low", 0, S)
    if kind == "bad json":
        write_store(directory, [row])
        con = sqlite3.connect(path)
        con.execute("UPDATE trials SET row = '{\"task\": '")
        con.commit()
        return f"trial '{'a' * 64}/cake/none/low/0': its row is not valid JSON"
    if kind == "missing field":
        del row["distance_cm"]
        write_store(directory, [row])
        return "row has no field 'distance_cm'"
    if kind == "bad value":
        row["result"] = "maybe"
        write_store(directory, [row])
        return "result = 'maybe' should be one of success, failure"
    write_store(directory, [], errors=[row])
    return "no finished trials (status 'done') to report (1 stored with an error)"


@pytest.mark.parametrize("kind", ["text", "foreign", "bad json", "missing field", "bad value", "only errors"])
def test_a_bad_store_is_one_clear_error(kind, tmp_path):
    good = tmp_path / "good"
    write_store(good, hand_rows())
    bad = tmp_path / "bad"
    message = corrupt(kind, bad)
    with pytest.raises(ResultsError, match=str(bad / "results.sqlite")) as err:
        build_report([good, bad], tmp_path / "out")
    assert message in str(err.value)
    assert not (tmp_path / "out").exists()  # nothing written before every store has been read


def test_a_method_no_registry_here_holds_is_reported_after_the_registered_ones(tmp_path):
    # a store from a plugin this process cannot import: its rows still count, under their own name
    rows = hand_rows() + [trial_row("oak sign", "elsewhere_method", "low", s, s % 2 == 0) for s in range(4)]
    write_store(tmp_path / "store", rows)
    report = build_report([tmp_path / "store"], tmp_path / "out")
    table4 = read_csv(report.path("table4"))
    assert list(table4) == ["none", "direct", "similarity", "elsewhere_method"]
    assert number(table4["elsewhere_method"]["success_pct"]) == 50.0
    assert number(table4["elsewhere_method"]["trials"]) == 4
    assert list(read_csv(report.path("figure5_csv"))) == ["none", "direct", "similarity", "elsewhere_method"]
    with open(report.path("ttests"), newline="", encoding="utf-8") as fh:
        pairs = {(r[0], r[1]) for r in list(csv.reader(fh))[1:]}
    assert ("none", "elsewhere_method") in pairs and ("direct", "elsewhere_method") in pairs


def test_cli_missing_store_is_one_line_and_exit_2(tmp_path):
    out = clt("report", tmp_path / "nowhere")
    assert out.returncode == 2
    assert out.stderr.strip() == (f"clt: error: {tmp_path / 'nowhere' / 'results.sqlite'}: no results store here "
                                  "(expected results.sqlite from clt sweep)")


def test_the_papers_numbers_as_transcribed_agree_with_each_other():
    paper = paper_results()
    fig = paper.figure5
    # Table 4's success rate of each method is the mean of its three Figure 5 bars ...
    for construal, rate in paper.construals["success_pct"].items():
        assert fig.loc[construal, ["low", "medium", "high"]].mean() == pytest.approx(rate, abs=0.01)
    # ... Table 3's of each map the mean over the four methods (bars printed to 0.1) ...
    for map_name, rate in paper.maps["success_pct"].items():
        assert fig[map_name].mean() == pytest.approx(rate, abs=0.05)
    # ... and the text's drops from the low to the high map follow from the bars
    assert fig["drop"].round(1).to_dict() == {"none": -18.5, "direct": -14.8, "similarity": -11.8,
                                              "clustering": -6.7}
    # its ten tasks are those of configs/paper.yaml, by their truth.xlsx names, in the same order
    assert paper.task_order == list(load_config(PROJECT_ROOT / "configs" / "paper.yaml").grid.tasks)
    assert paper.task_names["arrow of harming (instant damage ii)"] == "tipped arrow"


@pytest.mark.parametrize("successes, trials", [(0, 5), (3, 4), (18, 30), (30, 30), (212, 300)])
def test_success_intervals_are_wilson_score_intervals(successes, trials):
    from harness.report.tables import wilson_interval

    ci = stats.binomtest(successes, trials).proportion_ci(confidence_level=0.95, method="wilson")
    assert wilson_interval(successes, trials) == pytest.approx((100 * ci.low, 100 * ci.high), abs=1e-9)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))
