"""The results store on its own: what counts as done (and so is skipped by a resumed sweep),
errors run again and replaced, conditions kept apart, and files that are not stores refused."""

from __future__ import annotations

import json
import sqlite3

import pytest

from harness.experiment.store import FILE_NAME, ResultStore, trial_key
from clt_world.files import DataError
from results_store import trial_row

A, B = "a" * 64, "b" * 64


def test_an_errored_trial_is_not_done_so_the_next_sweep_runs_it_again(tmp_path):
    with ResultStore(tmp_path) as store:
        store.put_row(trial_row("cake", "none", "low", 0, True, config_hash=A), attempts=1)
        store.put_error(A, "hand", "cake", "none", "low", 1, attempts=3, error="RuntimeError: boom")
        assert store.done_keys(A) == {trial_key(A, "cake", "none", "low", 0)}
        assert store.done_keys() == {trial_key(A, "cake", "none", "low", 0)}
        assert [r["seed"] for r in store.rows()] == [0]          # an error has no row to report
        store.put_row(trial_row("cake", "none", "low", 1, False, config_hash=A), attempts=1)
        assert store.done_keys(A) == {trial_key(A, "cake", "none", "low", s) for s in (0, 1)}
    db = sqlite3.connect(tmp_path / FILE_NAME)
    (status, attempts, error, finished), = db.execute("SELECT status, attempts, error, finished_at FROM trials "
                                                      "WHERE seed = 1")
    db.close()
    assert (status, attempts, error) == ("done", 1, None)         # the success replaced the error
    assert finished.endswith("+00:00")                             # UTC, whatever the machine's zone


def test_the_store_makes_its_directory_and_keeps_an_errors_words(tmp_path):
    where = tmp_path / "results" / "paper"
    with ResultStore(where) as store:
        store.put_error(A, "hand", "cake", "none", "low", 0, attempts=2, error="RuntimeError: the game went away")
    assert (where / FILE_NAME).is_file()
    db = sqlite3.connect(where / FILE_NAME)
    assert list(db.execute("SELECT error, attempts, row FROM trials")) == [("RuntimeError: the game went away", 2,
                                                                            None)]
    (mode,), = db.execute("PRAGMA journal_mode")
    db.close()
    assert mode == "delete"                # a rollback journal: every commit lands in results.sqlite itself


def test_each_condition_has_its_own_done_trials_and_rows(tmp_path):
    with ResultStore(tmp_path) as store:
        store.put_row(trial_row("cake", "none", "low", 0, True, config_hash=A, condition="a"), attempts=1)
        store.put_row(trial_row("cake", "none", "low", 0, False, config_hash=B, condition="b"), attempts=2)
        assert store.done_keys(A) == {trial_key(A, "cake", "none", "low", 0)}
        assert store.done_keys(B) == {trial_key(B, "cake", "none", "low", 0)}
        assert [r["condition"] for r in store.rows(B)] == ["b"]
        assert sorted(r["condition"] for r in store.rows()) == ["a", "b"]
    with ResultStore(tmp_path, readonly=True) as store:             # what was written was committed
        assert len(store.done_keys()) == 2


def test_rows_come_back_as_written_in_key_order(tmp_path):
    rows = [trial_row("cake", c, "low", s, s % 2 == 0, config_hash=A) for c in ("similarity", "none") for s in (1, 0)]
    with ResultStore(tmp_path) as store:
        for r in rows:
            store.put_row(r, attempts=1)
        back = list(store.rows(A))
    assert back == sorted(rows, key=lambda r: trial_key(A, r["task"], r["construal"], r["map"], r["seed"]))


def test_a_store_that_is_not_one_is_refused_by_name(tmp_path):
    with pytest.raises(DataError, match=rf"{tmp_path / 'none' / FILE_NAME}: no results store here"):
        ResultStore(tmp_path / "none", readonly=True)
    (tmp_path / FILE_NAME).write_text("not sqlite", encoding="utf-8")
    with pytest.raises(DataError, match="not a results store"):
        ResultStore(tmp_path)
    other = tmp_path / "other"
    other.mkdir()
    db = sqlite3.connect(other / FILE_NAME)
    db.execute("CREATE TABLE trials (key TEXT, row TEXT)")
    db.commit()
    db.close()
    with pytest.raises(DataError, match=r"table trials has columns key, row"):
        ResultStore(other)


def test_a_row_that_is_not_json_is_named_by_its_trial(tmp_path):
    with ResultStore(tmp_path) as store:
        store.put_row(trial_row("cake", "none", "low", 0, True, config_hash=A), attempts=1)
    db = sqlite3.connect(tmp_path / FILE_NAME)
    db.execute("UPDATE trials SET row = '{broken'")
    db.commit()
    db.close()
    with ResultStore(tmp_path, readonly=True) as store:
        with pytest.raises(DataError, match=r"trial 'a{64}/cake/none/low/0': its row is not valid JSON"):
            list(store.rows())
    assert json.loads(json.dumps(trial_row("cake", "none", "low", 0, True)))   # the helper's rows are JSON
