"""Our rows in the authors' results layout: their loop's order and their conventions, cell by cell."""

from __future__ import annotations

import itertools

import pandas as pd

from harness.report.authors_xlsx import authors_plan, authors_rows, authors_time, sheet_names
from results_store import trial_row

TASKS = ("oak sign", "cake")        # the authors' task order for these two: oak sign first here


def table(rows: list[dict]) -> pd.DataFrame:
    return authors_rows(pd.DataFrame(rows), TASKS)


def test_rows_follow_the_authors_loop_task_then_abstraction_then_map_then_plans_per_replan_then_seed():
    grid = list(itertools.product(("cake", "oak sign"), ("none", "clustering", "direct", "similarity"),
                                  ("high", "low", "medium"), (3, 1), (1, 0)))
    rows = [trial_row(t, c, m, s, True, plans_per_replan=p) for t, c, m, p, s in reversed(grid)]
    out = table(rows)
    got = list(zip(out["iTask"], out["iAbs"], out["iSet"], out["iPPR"], out["iSeed"]))
    expected = [(t, a, m, p, s) for t in TASKS for a in (0, 1, 2, None) for m in (0, 1, 2) for p in (1, 3)
                for s in (0, 1)]
    assert got == expected
    assert list(out["iTrial"]) == list(range(len(grid)))


def test_tasks_outside_the_given_order_come_after_it_alphabetically():
    rows = [trial_row(t, "direct", "low", 0, True) for t in ("zebra spawn egg", "apple", "cake")]
    assert list(table(rows)["iTask"]) == ["cake", "apple", "zebra spawn egg"]


def test_cells_keep_the_authors_conventions():
    rows = [trial_row("cake", "similarity", "medium", 4, False, plan_time_s=90.0, distance_cm=1234,
                      last_plan=(("house", ("egg", "sugar")), ("farm", ("wheat",)))),
            trial_row("cake", "none", "high", 4, True)]
    similarity, none = table(rows).to_dict("records")
    assert (similarity["iAbs"], similarity["iSet"], similarity["result"]) == (1, 1, -1)
    assert (none["iAbs"], none["iSet"], none["result"]) == (None, 2, 1)
    assert similarity["tPlan"] == 1.5 and similarity["tRun"] == 1.0 and similarity["tTotal"] == 2.5   # minutes
    assert similarity["dMC"] == 1234 and similarity["tMC"] == 1200 and similarity["nObs"] == 7
    assert similarity["nPS"] == 2 and similarity["nRunNP"] == 0 and similarity["nRun"] == 2
    assert similarity["lastPlan"] == "[('house', ['egg', 'sugar']), ('farm', ['wheat'])]"
    assert similarity["tsStart"] == "2026-12-15 20:00:00" and similarity["tsEnd"] == "2026-12-15 20:01:30"
    assert authors_time("2026-01-02T03:04:05Z") == "2026-01-02 03:04:05"
    assert authors_plan([["lake", ["boat"]]]) == "[('lake', ['boat'])]"


def test_sheet_names_are_excel_safe_and_distinct():
    labels = ["a/b", "a:b", "x" * 40, "x" * 40 + "y", "conditions", "Conditions"]
    names = sheet_names(labels)
    assert names["a/b"] == "a_b" and names["a:b"] == "a_b~2"
    assert names["x" * 40] == "x" * 28 and names["x" * 40 + "y"] == "x" * 27 + "~2"
    assert names["conditions"] == "conditions~2" and names["Conditions"] == "Conditions~3"
    assert all(len(n) <= 31 for n in names.values())
    assert sheet_names([""]) == {"": "trials"}


def test_the_workbook_has_a_sheet_per_condition_and_says_which_is_which(tmp_path):
    import openpyxl

    from harness.report.authors_xlsx import write_authors_xlsx
    from harness.report.conditions import Condition

    rows = {"paper": pd.DataFrame([trial_row("cake", "direct", "low", 0, True)]),
            "paper/text": pd.DataFrame([trial_row("cake", "none", "high", 1, False)] * 2)}
    conditions = [Condition("paper", "paper", "a" * 64, "results/paper", 1, ("mock",), ("glove",), ("0.1",)),
                  Condition("paper/text", "paper_text", "b" * 64, "results/text", 2, ("mock",), ("glove",), ("0.1",))]
    out = write_authors_xlsx(rows, conditions, TASKS, tmp_path / "trials.xlsx")
    book = openpyxl.load_workbook(out)
    assert book.sheetnames == ["paper", "paper_text", "conditions"]
    about = list(book["conditions"].iter_rows(values_only=True))
    assert about == [("sheet", "condition", "config_hash", "results", "trials"),
                     ("paper", "paper", "a" * 64, "results/paper", 1),
                     ("paper_text", "paper_text", "b" * 64, "results/text", 2)]
    text = list(book["paper_text"].iter_rows(values_only=True))
    assert len(text) == 3 and text[1][:6] == (0, "cake", None, 2, 1, 1)
