"""The one scheduler behind both executors, on real mock servers and real worker processes or Ray
actors: a trial that overruns experiment.trial_timeout_s is retried on a fresh worker; a worker
killed mid-trial is replaced; the store ends with every trial once; a re-run resumes."""

from __future__ import annotations

import os
import signal
import sqlite3
import threading
import time
from pathlib import Path

import pytest

from harness.config import load_config
from harness.experiment.sweep import run_sweep
from test_sweep import RAY, mock_pids_under, small, stored

EXECUTORS = ["local", pytest.param("ray", marks=RAY)]


def parent_of(pid: int) -> int:
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def kill_mid_sweep(out: Path, sweep: threading.Thread, stored_first: int, kill):
    """Once ``stored_first`` trials are in the store, ``kill(mock pids)`` (a sweep's mock servers
    show which workers are at work): what it returns (what it killed), or None to look again."""
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and sweep.is_alive():
        try:
            started = len(stored(out)) >= stored_first
        except sqlite3.OperationalError:          # the store or its table is not there yet
            started = False
        mocks = mock_pids_under(os.getpid()) if started else []
        killed = kill(mocks) if mocks else None
        if killed is not None:
            return killed
        time.sleep(0.05)
    return None


def kill_worker(mocks: list[int]) -> int:
    """The worker process (or Ray actor) that started the first mock, killed."""
    worker = parent_of(mocks[0])
    os.kill(worker, signal.SIGKILL)
    return worker


def wait_until(condition, what: str, within: float = 120.0) -> None:
    deadline = time.monotonic() + within
    while not condition():
        assert time.monotonic() < deadline, f"not seen within {within:g} s: {what}"
        time.sleep(0.05)


@pytest.mark.parametrize("executor", EXECUTORS)
def test_a_trial_that_overruns_its_time_is_retried_on_a_fresh_worker_then_stored_as_an_error(
        tmp_path, executor, caplog):
    # a free-clock mock whose missions start ten minutes after they are asked for: no trial can end in time
    cfg = load_config(small(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [none], seeds: [0]}",
                            "backend: {mock_clock: free, mock_start_delay_s: 600}",
                            "experiment: {retries: 1, trial_timeout_s: 5}"))
    summary = run_sweep(cfg, tmp_path / "out", workers=1, executor=executor)
    assert summary.errors == 1 and summary.done == 0
    ((status, attempts, error, row),) = stored(tmp_path / "out").values()
    assert (status, attempts, row) == ("error", 2, None)
    assert error == "worker 1 overran experiment.trial_timeout_s (5 s)"
    overran = [r.getMessage() for r in caplog.records if "overran" in r.getMessage()]
    assert overran == [f"worker {w} overran experiment.trial_timeout_s (5 s); starting a new worker" for w in (0, 1)]
    wait_until(lambda: not mock_pids_under(os.getpid()), "the killed workers' mock servers gone")


@pytest.mark.parametrize("executor", EXECUTORS)
def test_a_killed_worker_is_replaced_every_trial_is_stored_once_and_a_rerun_resumes(tmp_path, executor, caplog):
    out = tmp_path / "out"
    first = run_sweep(load_config(small(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [none], "
                                                  "seeds: [0]}")), out, workers=1, executor=executor)
    assert first.done == 1
    before = stored(out)
    cfg = load_config(small(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [none], seeds: [0, 1, 2, 3]}"))
    result = {}
    sweep = threading.Thread(target=lambda: result.update(s=run_sweep(cfg, out, workers=1, executor=executor)),
                             daemon=True)
    sweep.start()
    killed = kill_mid_sweep(out, sweep, 2, kill_worker)     # a trial of this sweep stored: the next one runs
    sweep.join(600)
    assert killed is not None and not sweep.is_alive()
    summary = result["s"]
    assert summary.skipped == 1 and summary.done == 3 and summary.errors == 0
    after = stored(out)
    assert len(after) == 4 and all(v[0] == "done" for v in after.values())
    assert max(v[1] for v in after.values()) == 2          # the killed worker's trial ran again
    for key, value in before.items():
        assert after[key] == value                         # the trial done before was not run again
    assert any(r.getMessage().startswith("worker 0 died") and "starting a new worker" in r.getMessage()
               for r in caplog.records)
    again = run_sweep(cfg, out, workers=1, executor=executor)
    assert (again.skipped, again.done, again.errors) == (4, 0, 0) and stored(out) == after
