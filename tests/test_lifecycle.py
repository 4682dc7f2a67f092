"""Nothing left behind, nothing shared by accident, over real processes: a stopped or killed sweep
leaves no worker or mock server, a store has one writer and holds its finished trials in its one
file, a read-only store can be reported, a refused connection is told at once, and a local Ray
listens on loopback only."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from harness import PROJECT_ROOT
from harness.config import load_config
from harness.experiment.store import ResultStore
from harness.experiment.sweep import run_sweep
from harness.malmo.client import MalmoEnvClient, MalmoUnavailable
from harness.processes import Interrupted, stop_signals
from process_tree import alive, cmdline, is_loopback, listening, started  # noqa: F401 - started: a fixture
from results_store import trial_row, write_store
from test_sweep import RAY

DEMO = PROJECT_ROOT / "configs" / "demo.yaml"
#: Six quick teleport trials: enough that a sweep is still running when its first trial is stored.
SIX = "grid: {maps: [low], tasks: [oak sign, cake, dark oak boat], construals: [none, direct], seeds: [0]}"


def condition(tmp_path: Path, grid: str = SIX) -> Path:
    path = tmp_path / "six.yaml"
    path.write_text(f"extends: {DEMO}\n{grid}\n", encoding="utf-8")
    return path


def sweep_argv(config: Path, out: Path, workers: int = 2) -> list[str]:
    return [sys.executable, "-m", "harness", "--log-level", "WARNING", "sweep", "--config", str(config), "--out",
            str(out), "--workers", str(workers), "--no-progress"]


def done_rows(store: Path) -> dict[str, str]:
    con = sqlite3.connect(f"{store.resolve().as_uri()}?mode=ro", uri=True)
    try:
        return dict(con.execute("SELECT key, row FROM trials WHERE status = 'done'"))
    finally:
        con.close()


def wait_for(what, deadline_s: float, every_s: float = 0.1):
    """``what()`` once it is truthy; fails the test after ``deadline_s``."""
    deadline = time.monotonic() + deadline_s
    while time.monotonic() < deadline:
        value = what()
        if value:
            return value
        time.sleep(every_s)
    pytest.fail(f"not within {deadline_s:g} s: {getattr(what, '__doc__', None) or what}")


def stored_rows(out: Path) -> dict[str, str]:
    """The finished rows of a sweep that may not have made its store yet."""
    try:
        return done_rows(out / "results.sqlite")
    except sqlite3.Error:
        return {}


def workers_and_mocks(procs) -> tuple[set, set]:
    lines = {p: cmdline(p[0]) for p in procs}
    return ({p for p, c in lines.items() if "multiprocessing.spawn" in c and "resource_tracker" not in c},
            {p for p, c in lines.items() if "mock_minecraft" in c})


def test_sigterm_stops_every_worker_and_mock_and_the_store_resumes(tmp_path, started, clt_dir):
    config, out = condition(tmp_path), tmp_path / "out"
    env = {**os.environ, "CLT_DATA": str(clt_dir)}
    sweep = started.popen(sweep_argv(config, out), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def running():
        """a finished trial stored, and two workers with a mock server each"""
        first, procs = stored_rows(out), started.tree(sweep)
        workers, mocks = workers_and_mocks(procs)
        return (first, procs) if first and len(workers) == 2 and len(mocks) == 2 else None

    first, procs = wait_for(running, 240)
    sweep.send_signal(signal.SIGTERM)
    stdout, stderr = sweep.communicate(timeout=60)
    assert sweep.returncode == 143, stderr
    assert "starting 2 local worker(s)" in stdout
    assert stderr.splitlines() == [f"clt: interrupted by SIGTERM; the finished trials are stored in "
                                   f"{out / 'results.sqlite'}: run the same command again to resume"], stderr
    wait_for(lambda: not any(alive(p) for p in procs), 10)        # every worker and mock, by pid
    # the store file alone, copied, holds every trial the sweep finished
    finished = done_rows(out / "results.sqlite")
    assert len(first) <= len(finished) < 6
    (tmp_path / "copy").mkdir()
    shutil.copy(out / "results.sqlite", tmp_path / "copy" / "results.sqlite")
    assert done_rows(tmp_path / "copy" / "results.sqlite") == finished
    again = subprocess.run(sweep_argv(config, out), env=env, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert f"{6 - len(finished)} trial(s) run" in again.stdout and f"{len(finished)} already stored" in again.stdout
    after = done_rows(out / "results.sqlite")
    assert len(after) == 6 and all(after[k] == v for k, v in finished.items())


#: A walk and a trial that take minutes of wall time (the mock's world on the wall clock, at real
#: time), so that they are surely running when the signal comes.
REAL_TIME = ("--set", "backend.mock_clock=free", "--set", "mission.ms_per_tick=50", "--set", "agent.motion=continuous")


@pytest.mark.parametrize("command, stop, whole_group", [
    (("walk", "--map", "high", "--to", "hospital"), signal.SIGINT, True),      # Ctrl-C at a terminal
    (("trial", "--task", "cake", "--construal", "none", "--map", "low", "--seed", "0"), signal.SIGHUP, False),
], ids=["walk, Ctrl-C", "trial, SIGHUP"])         # SIGTERM: the sweep's test
def test_a_stop_signal_ends_a_walk_or_a_trial_with_its_mock_server(command, stop, whole_group, started, clt_dir):
    argv = [sys.executable, "-m", "harness", "--log-level", "WARNING", command[0], "--config", str(DEMO),
            *command[1:], *REAL_TIME]
    proc = started.popen(argv, env={**os.environ, "CLT_DATA": str(clt_dir)}, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)

    def mock():
        """the command's mock server, with its mission started"""
        procs = started.tree(proc)
        return procs if workers_and_mocks(procs)[1] else None

    procs = wait_for(mock, 120)
    time.sleep(1.0)                 # into the mission
    if whole_group:
        os.killpg(proc.pid, stop)
    else:
        proc.send_signal(stop)
    _, stderr = proc.communicate(timeout=60)
    assert (proc.returncode, stderr) == (128 + stop, f"clt: interrupted by {stop.name}\n")
    assert not any(alive(p) for p in procs)           # stopped before the command ended


def test_a_stop_signal_that_comes_while_a_finaliser_runs_is_not_lost():
    class Closing:
        def __del__(self):          # as a ZipFile closes itself when the garbage collector drops it
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.1)

    with pytest.raises(Interrupted) as err:
        with stop_signals():
            Closing()
            for _ in range(300):
                time.sleep(0.01)
    assert err.value.signum == signal.SIGTERM and err.value.exit_code == 143


def test_kill_9_of_the_driver_alone_leaves_no_worker_or_mock_and_the_store_file_holds_its_trials(
        tmp_path, started, clt_dir):
    config, out = condition(tmp_path), tmp_path / "out"
    sweep = started.popen(sweep_argv(config, out), env={**os.environ, "CLT_DATA": str(clt_dir)},
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def running():
        """a finished trial stored, and two workers with a mock server each"""
        procs = started.tree(sweep)
        workers, mocks = workers_and_mocks(procs)
        return procs if stored_rows(out) and len(workers) == 2 and len(mocks) == 2 else None

    procs = wait_for(running, 240)
    os.kill(sweep.pid, signal.SIGKILL)          # the driver only: its children are not signalled
    sweep.wait(10)
    wait_for(lambda: not any(alive(p) for p in procs), 10)
    # no chance to tidy up: still, the store file alone holds every trial stored
    finished = done_rows(out / "results.sqlite")
    (tmp_path / "copy").mkdir()
    shutil.copy(out / "results.sqlite", tmp_path / "copy" / "results.sqlite")
    assert finished and done_rows(tmp_path / "copy" / "results.sqlite") == finished


def test_a_second_sweep_on_a_store_being_written_is_refused(tmp_path, started, clt_dir):
    config, out = condition(tmp_path), tmp_path / "out"
    env = {**os.environ, "CLT_DATA": str(clt_dir)}
    first = started.popen(sweep_argv(config, out), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    lock = out / "results.sqlite.lock"
    wait_for(lambda: lock.is_file() and lock.read_text().strip() == str(first.pid), 120)
    second = subprocess.run(sweep_argv(config, out, workers=1), env=env, capture_output=True, text=True, timeout=120)
    assert second.returncode == 2
    assert second.stderr == (f"clt: error: {out / 'results.sqlite'}: another sweep (pid {first.pid}) is writing this "
                             "results store; wait for it to end or stop it, or give another --out\n")
    assert first.poll() is None                 # the first goes on
    first.send_signal(signal.SIGTERM)
    assert first.wait(60) == 143


def read_only_report(stores: Path, out: Path) -> subprocess.CompletedProcess:
    """``clt report`` of every directory in ``stores``, with ``stores`` mounted read-only (in a
    private mount namespace: the mount ends with the command, whatever happens), or, where no
    namespace can be made, as a non-root user who cannot write there."""
    report = [sys.executable, "-m", "harness", "report", *map(str, sorted(stores.iterdir())), "--out", str(out)]
    script = ('mount --bind "$1" "$1" && mount -o remount,bind,ro "$1" && ! touch "$1/probe" 2>/dev/null '
              '&& shift && exec "$@"')
    if shutil.which("unshare") and subprocess.run(["unshare", "--mount", "--map-root-user", "true"]).returncode == 0:
        argv = ["unshare", "--mount", "--map-root-user", "sh", "-c", script, "sh", str(stores), *report]
    else:
        assert os.geteuid() != 0, "no mount namespace, and root writes whatever the file modes: no read-only store"
        for path in sorted(stores.rglob("*"), reverse=True) + [stores]:
            path.chmod(0o555 if path.is_dir() else 0o444)
        argv = report
    return subprocess.run(argv, capture_output=True, text=True, timeout=120, cwd=PROJECT_ROOT)


def test_report_reads_stores_on_a_read_only_disk(tmp_path):
    def rows(condition):
        return [trial_row("cake", construal, "low", seed, seed % 2 == 0, condition=condition,
                          config_hash=condition[0] * 64) for construal in ("none", "direct") for seed in range(3)]

    stores = tmp_path / "stores"
    write_store(stores / "wal", rows("wal"))      # as earlier versions wrote it: read, it needs a -shm beside it
    with ResultStore(stores / "rollback") as s:   # as the sweep writes it now
        for row in rows("rollback"):
            s.put_row(row, 1)
    (stores / "rollback" / "results.sqlite.lock").unlink()
    done = read_only_report(stores, tmp_path / "report")
    assert done.returncode == 0, done.stderr
    for condition in ("wal", "rollback"):
        assert f"| {condition} | none | 66.7 [20.8, 93.9] | 3 |" in done.stdout
        assert sorted(p.name for p in (stores / condition).iterdir()) == ["results.sqlite"]   # nothing beside it


def closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_refused_connection_fails_at_once_with_the_usual_message():
    port = closed_port()
    client = MalmoEnvClient("127.0.0.1", port, connect_timeout=30.0)
    t0 = time.monotonic()
    with pytest.raises(MalmoUnavailable) as err:
        client.connect()
    assert time.monotonic() - t0 < 2.0
    assert str(err.value).startswith(f"no Malmo at 127.0.0.1:{port} — start Minecraft with launchClient.sh -port "
                                     f"{port} -env, or use --backend mock (cannot connect to 127.0.0.1:{port}:")
    assert "refused" in str(err.value)


def test_a_client_that_accepts_but_does_not_answer_yet_is_connected_to():
    with socket.create_server(("127.0.0.1", 0)) as starting:      # listening, nothing accepted or said yet
        client = MalmoEnvClient("127.0.0.1", starting.getsockname()[1], connect_timeout=30.0)
        client.connect()
        peer, _ = starting.accept()
        with peer:
            assert peer.recv(64).endswith(b"<MalmoEnv0.37.0/>")    # the hello came through
        client.close()


def test_workers_are_capped_at_the_trials_to_run_with_a_warning_above_the_cpus(tmp_path, caplog):
    cpus = os.cpu_count() or 1
    seeds = list(range(cpus + 1))
    cfg = load_config(condition(tmp_path, f"grid: {{maps: [low], tasks: [cake], construals: [none], seeds: {seeds}}}"))
    heard = []

    class Enough(Exception):
        pass

    def counted(summary):
        heard.append(summary.workers)
        raise Enough                       # before any worker starts

    for workers in (64, cpus + 1):
        with pytest.raises(Enough):
            run_sweep(cfg, tmp_path / "out", workers=workers, on_start=counted)
    assert heard == [cpus + 1, cpus + 1]
    crowded = [r.getMessage() for r in caplog.records if "workers on" in r.getMessage()]
    assert crowded and crowded[0].startswith(f"{cpus + 1} workers on {cpus} CPUs")


def test_a_mock_listening_beyond_loopback_says_it_has_no_authentication():
    mock = subprocess.Popen([sys.executable, "-m", "mock_minecraft", "--port", "0", "--host", "0.0.0.0"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        lines = []
        for line in mock.stderr:
            lines.append(line)
            if "listening on" in line:
                break
    finally:
        mock.terminate()
        mock.wait(10)
    said = "".join(lines)
    assert "WARNING" in said and "--host 0.0.0.0" in said and "no authentication" in said, said


@RAY
def test_a_local_ray_sweep_listens_on_loopback_only(tmp_path):
    cfg = load_config(condition(tmp_path, "grid: {maps: [low], tasks: [oak sign], construals: [none, direct], "
                                          "seeds: [0]}"))
    seen: list = []

    def sockets(summary):
        """every listening socket of this process and all it started, while the Ray workers run"""
        from process_tree import descendants

        pids = {os.getpid()} | {p for p, _ in descendants(os.getpid())}
        seen.extend((cmdline(pid), address, port) for pid, address, port in listening(pids))

    summary = run_sweep(cfg, tmp_path / "out", workers=2, executor="ray", progress=sockets)
    assert summary.done == 2
    owners = {(command.split() or [""])[0].rsplit("/", 1)[-1] for command, _, _ in seen}
    assert {"gcs_server", "raylet"} <= owners, owners                # Ray's servers were looked at,
    assert any(o.startswith("ray::TrialWorker") for o in owners), owners    # and its workers
    assert [(command[:60], str(a), port) for command, a, port in seen if not is_loopback(a)] == []


def test_the_row_json_of_a_recorded_trial_names_its_record(tmp_path, clt_dir):
    record = tmp_path / "t.jsonl.gz"
    done = subprocess.run([sys.executable, "-m", "harness", "--log-level", "WARNING", "trial", "--config", str(DEMO),
                           "--task", "oak sign", "--construal", "none", "--map", "low", "--seed", "0",
                           "--record", str(record)], capture_output=True, text=True, timeout=300,
                          env={**os.environ, "CLT_DATA": str(clt_dir)})
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["record"] == str(record) and record.is_file()
