"""The sweep on real mock servers: rows stored, resume after kill -9, retries, a killed mock
replaced, the Ray executor agreeing with the local one."""

from __future__ import annotations

import os
import re
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from harness import PROJECT_ROOT
from harness.config import config_hash, load_config
from harness.experiment.row import comparable
from harness.experiment.store import ResultStore
from harness.experiment.sweep import grid, run_sweep

#: The tests that start Ray run one after another in one of make test's processes (pytest-xdist's
#: loadgroup): a Ray cluster started while another one runs on the machine joins it.
RAY = pytest.mark.xdist_group("ray")

DEMO = PROJECT_ROOT / "configs" / "demo.yaml"


def small(tmp_path: Path, *lines: str, name: str = "small") -> Path:
    """A condition file extending the demo config."""
    path = tmp_path / f"{name}.yaml"
    path.write_text("\n".join([f"extends: {DEMO}", *lines]) + "\n", encoding="utf-8")
    return path


def stored(out: Path) -> dict[str, tuple[str, int, str | None, str | None]]:
    db = sqlite3.connect(f"file:{out / 'results.sqlite'}?mode=ro", uri=True)   # read-only: never creates the file
    try:
        return {k: (s, a, e, r) for k, s, a, e, r in db.execute("SELECT key, status, attempts, error, row FROM trials")}
    finally:
        db.close()


def test_a_small_grid_stores_one_row_per_trial(tmp_path):
    cfg = load_config(small(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [none, similarity], seeds: [0, 1]}"))
    summary = run_sweep(cfg, tmp_path / "out", workers=2)
    assert summary.total == summary.done == 4 and summary.errors == 0
    with ResultStore(tmp_path / "out", readonly=True) as store:
        rows = list(store.rows())
    digest = config_hash(cfg)
    assert sorted((r["construal"], r["seed"]) for r in rows) == [("none", 0), ("none", 1), ("similarity", 0),
                                                                  ("similarity", 1)]
    assert all(r["config_hash"] == digest and r["condition"] == "small" and r["task"] == "oak sign" for r in rows)
    again = run_sweep(cfg, tmp_path / "out", workers=2)
    assert again.skipped == 4 and again.done == 0


def test_kill_9_mid_sweep_then_resume_runs_every_trial_exactly_once(tmp_path, clt_dir):
    path = small(tmp_path, "grid: {maps: [low], tasks: [oak sign, cake], seeds: [0, 1]}")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "harness", "--log-level", "WARNING", "sweep", "--config", str(path), "--out",
           str(out), "--workers", "1", "--no-progress"]
    env = {**os.environ, "CLT_DATA": str(clt_dir)}
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.monotonic() + 240
    before: dict = {}
    while time.monotonic() < deadline:
        try:
            before = {k: v for k, v in stored(out).items() if v[0] == "done"}
        except sqlite3.OperationalError:       # the store or its table is not there yet
            before = {}
        if len(before) >= 3:
            break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)        # the driver, its workers and their mock servers
    proc.wait(10)
    total = len(grid(load_config(path)))
    assert 3 <= len(before) < total, "the sweep was not killed mid-run"
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    after = stored(out)
    assert len(after) == total and all(v[0] == "done" for v in after.values())
    for key, value in before.items():
        assert after[key] == value                 # finished trials were not run again
    assert f"{total - len(before)} trial(s) run" in done.stdout and f"{len(before)} already stored" in done.stdout


@pytest.mark.parametrize("executor", ["local", pytest.param("ray", marks=RAY)])
def test_a_trial_that_raises_is_stored_with_its_error_after_its_retries_and_run_again_by_the_next_sweep(
        tmp_path, executor):
    # the mock refuses a saved-world mission, so every trial fails to start its first mission
    cfg = load_config(small(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [none], seeds: [0]}",
                            "mission: {world: file, world_file: /nowhere/town}",
                            "backend: {start_timeout_s: 0.5}", "experiment: {retries: 2}"))
    summary = run_sweep(cfg, tmp_path / "out", workers=1, executor=executor)
    assert summary.errors == 1 and summary.done == 0
    ((status, attempts, error, row),) = stored(tmp_path / "out").values()
    assert status == "error" and attempts == 3 and row is None      # the first try and two retries
    assert "refused to start the mission" in error
    again = run_sweep(cfg, tmp_path / "out", workers=1, executor=executor)
    assert again.skipped == 0 and again.errors == 1                 # an error is not done: it is tried again


def mock_pids_under(pid: int) -> list[int]:
    """Mock server processes descending from ``pid``."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
                cmdline = (entry / "cmdline").read_bytes()
            except OSError:
                continue
            parents[int(entry.name)] = (int(stat.rsplit(")", 1)[1].split()[1]), b"mock_minecraft" in cmdline)
    found = []
    for p, (parent, is_mock) in parents.items():
        q = parent
        while is_mock and q > 1:
            if q == pid:
                found.append(p)
                break
            q = parents.get(q, (1, False))[0]
    return found


def test_a_killed_mock_is_replaced_and_the_sweep_completes(tmp_path):
    cfg = load_config(small(tmp_path, "grid: {maps: [low], tasks: [lava], construals: [similarity], seeds: [0, 1, 2, 3]}",
                            "agent: {motion: continuous}", "trial: {max_plans: 3}"))
    out = tmp_path / "out"
    result = {}
    sweep = threading.Thread(target=lambda: result.update(s=run_sweep(cfg, out, workers=1)), daemon=True)
    sweep.start()
    killed = None
    deadline = time.monotonic() + 120
    while killed is None and time.monotonic() < deadline and sweep.is_alive():
        pids = mock_pids_under(os.getpid())
        try:
            started = pids and len(stored(out)) >= 1    # one trial stored: the next ones are still to run
        except sqlite3.OperationalError:
            started = False
        if started:
            os.kill(pids[0], signal.SIGKILL)
            killed = pids[0]
        time.sleep(0.05)
    sweep.join(600)
    assert killed is not None and not sweep.is_alive()
    summary = result["s"]
    assert summary.done == 4 and summary.errors == 0
    rows = stored(out)
    assert max(v[1] for v in rows.values()) == 2          # the interrupted trial ran again
    assert killed not in mock_pids_under(os.getpid())


@RAY
def test_the_ray_executor_gives_the_rows_of_the_local_one(tmp_path):
    cfg = load_config(small(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [direct, clustering], seeds: [0]}"))
    local = run_sweep(cfg, tmp_path / "local", workers=1, executor="local")
    ray = run_sweep(cfg, tmp_path / "ray", workers=2, executor="ray")
    assert local.done == ray.done == 2

    def rows(out):
        with ResultStore(out, readonly=True) as store:
            return sorted((comparable(r) for r in store.rows()), key=lambda r: r["trial_id"])

    assert rows(tmp_path / "local") == rows(tmp_path / "ray")


def test_records_of_failed_trials_only_are_kept_and_named_in_their_rows(tmp_path, clt_dir):
    path = small(tmp_path, "grid: {maps: [low], tasks: [dark oak boat, lava], construals: [direct], seeds: [3]}")
    out = tmp_path / "out"
    env = {**os.environ, "CLT_DATA": str(clt_dir)}
    done = subprocess.run([sys.executable, "-m", "harness", "--log-level", "WARNING", "sweep", "--config", str(path),
                           "--out", str(out), "--workers", "1", "--no-progress", "--record", "failures"],
                          env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with ResultStore(out, readonly=True) as store:
        rows = {r["task"]: r for r in store.rows()}
    assert rows["dark oak boat"]["result"] == "success" and rows["dark oak boat"]["record"] is None
    assert rows["lava"]["result"] == "failure"
    record = out / rows["lava"]["record"]
    assert [p.name for p in (out / "records").iterdir()] == [record.name]
    shown = subprocess.run([sys.executable, "-m", "harness", "show", str(record)], env=env, capture_output=True,
                           text=True, timeout=120)
    assert shown.returncode == 0 and "run 5: plan" in shown.stdout and "lava" in shown.stdout
    report = subprocess.run([sys.executable, "-m", "harness", "report", str(out)], env=env, capture_output=True,
                            text=True, timeout=300)
    assert report.returncode == 0, report.stderr
    text = (out / "report" / "report.md").read_text(encoding="utf-8")
    links = re.findall(r"^- \[small: (.*?)\]\((failed/[^)]+\.png)\)$", text, flags=re.M)
    assert [what for what, _ in links] == ["lava / direct / low / seed 3"]
    assert (out / "report" / links[0][1]).read_bytes()[:4] == b"\x89PNG"
