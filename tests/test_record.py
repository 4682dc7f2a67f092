"""Trial records on real mock servers: recorded plan runs, replayed, changed, cut short and shown.

Plan runs are recorded through the harness's own client on ``python -m mock_minecraft`` (started
as a subprocess), with the demo config; ``clt replay`` and ``clt show`` run as real processes.
"""

from __future__ import annotations

import dataclasses
import gzip
import json
import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

import mission_xml
from harness import PROJECT_ROOT
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.commands.errors import EXIT_DATA, EXIT_NO_GAME, EXIT_NOT_REACHED, EXIT_USAGE
from harness.config import load_config, with_overrides
from harness.experiment.recording import finish_record, open_trial_record, record_mode, record_path
from harness.malmo.backends import MockServer
from harness.malmo.record import Recorder, RecordError, RecordIncomplete, read_record
from harness.malmo.replay import replay_record

SEED = 0
MAP = "low"


@pytest.fixture(scope="module")
def cfg():
    return load_config(PROJECT_ROOT / "configs" / "demo.yaml")


@pytest.fixture(scope="module")
def mock():
    server = MockServer()
    yield server.address
    server.stop()


def findable(world, cfg) -> PlanVisit:
    """An item whose Malmo type stands for it alone, lying nearest the house's middle (the search passes it)."""
    mx, mz = world.town.location("house").middle
    placed = [p for p in mission_xml.item_placements(world, MAP, SEED, cfg.mission.placement)
              if p.location == "house" and p.malmo_type != "air" and len(world.items.names_of_type(p.malmo_type)) == 1]
    best = min(placed, key=lambda p: (p.x + 0.5 - mx) ** 2 + (p.z + 0.5 - mz) ** 2)
    return PlanVisit("house", (best.name,))


FAILING = (PlanVisit("lake", ("cake",)),)   # no cake is drawn on the demo's low map at the lake


def run_plans(world, cfg, address, rec, plans):
    """Run ``plans`` one after another (each starting where the last ended), recording into ``rec``."""
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name=MAP, seed=SEED)
    start = mission_xml.agent_start(world, SEED)
    results = []
    with client_for(address, cfg) as client:
        client.recorder = rec
        for plan in plans:
            results.append(run_plan(client, world, nav, map_name=MAP, plan=plan, start=start, mission_for=build,
                                    route_mode=cfg.agent.route, search_ticks=search_ticks(cfg)))
            start = results[-1].end
    return results


@pytest.fixture(scope="module")
def recorded(world, cfg, mock, tmp_path_factory):
    """A record of two plan runs: the first finds its item, the second fails."""
    path = tmp_path_factory.mktemp("records") / "trial.jsonl.gz"
    rec = Recorder(path, trial="demo/oak sign/low/none/0",
                   meta={"backend": {"kind": "mock", "ticks_per_step": 1, "lag_ticks": 0}})
    rec.note("setup", comment="two plan runs")
    results = run_plans(world, cfg, mock, rec, [(findable(world, cfg),), FAILING])
    rec.close(success=False)
    return path, results


def clt(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True,
                          cwd=PROJECT_ROOT, timeout=timeout)


def rewrite(src: Path, dest: Path, change) -> None:
    """Copy a record line by line, ``change(line_number, event)`` returning the event to write."""
    with gzip.open(src, "rt", encoding="utf-8") as fin, gzip.open(dest, "wt", encoding="utf-8") as fout:
        for n, line in enumerate(fin, 1):
            fout.write(json.dumps(change(n, json.loads(line))) + "\n")


def test_the_record_holds_every_mission_step_and_plan_run(recorded):
    path, results = recorded
    record = read_record(path)
    assert record.header["format"] == "clt-record" and record.trial == "demo/oak sign/low/none/0"
    assert record.problem is None and record.end["success"] is False
    runs = record.runs()
    assert [r.number for r in runs] == [1, 2]
    assert [n.kind for n in record.notes] == ["setup", "plan_run_start", "plan_run_end",
                                              "plan_run_start", "plan_run_end"]
    for run, result in zip(runs, results):
        (mission,) = run.missions
        assert len(mission.steps) == result.steps            # every step the body took is in the record
        assert mission.end["reason"] == "done" and mission.steps[-1].done   # the exit marker ended it
        assert (mission.first["XPos"], mission.first["ZPos"]) == pytest.approx(result.start)
        assert run.end == json.loads(json.dumps(dataclasses.asdict(result)))
        assert run.start["visits"][0]["location"] == result.route[0]
        assert all(s.obs is not None and "XPos" in s.obs for s in mission.steps)
        assert "<Mission" in mission.xml and mission.token.endswith(":1")
    assert runs[0].end["success"] and not runs[1].end["success"]
    assert runs[1].end["failed_searches"] == [["cake", "lake"]]


def test_a_record_made_on_the_mock_replays_on_the_mock_without_divergence(recorded, mock, cfg):
    path, results = recorded
    with client_for(mock, cfg) as client:
        replays = replay_record(read_record(path), client)
    assert [r.divergence for r in replays] == [None, None]
    assert [r.steps_replayed for r in replays] == [r.steps for r in results]
    assert [r.run for r in replays] == [1, 2]


def test_clt_replay_starts_its_own_mock_and_finds_no_divergence(recorded):
    path, results = recorded
    out = clt("replay", str(path))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "on mock (ticks per step 1, lag 0)" in out.stdout
    assert f"run 1, mission 1: identical over {results[0].steps}/{results[0].steps} steps" in out.stdout
    assert "summary: 2 mission(s) replayed, 2 identical, 0 diverged" in out.stdout
    lagged = clt("replay", str(path), "--lag", "3")       # the same commands on a mock whose observations lag
    assert lagged.returncode == EXIT_NOT_REACHED and "on mock (ticks per step 1, lag 3)" in lagged.stdout
    assert "run 1, mission 1: DIVERGES at step" in lagged.stdout


def test_a_changed_command_is_reported_at_its_step(recorded, tmp_path):
    path, _ = recorded
    record = read_record(path)
    second = record.missions[1]
    step = next(s for s in second.steps[5:] if s.commands and s.commands[0].startswith("tp "))
    changed = tmp_path / "changed.jsonl.gz"

    def move_east(n, event):
        if n == step.line:
            _tp, x, y, z = event["cmd"][0].split()
            event["cmd"] = [f"tp {float(x) + 4:.3f} {y} {z}"]
        return event

    rewrite(path, changed, move_east)
    out = clt("replay", str(changed))
    assert out.returncode == EXIT_NOT_REACHED, out.stdout + out.stderr
    assert "run 1, mission 1: identical" in out.stdout
    assert f"run 2, mission 2: DIVERGES at step {step.index} (record line {step.line}): position:" in out.stdout
    assert "4.000 blocks apart" in out.stdout
    assert "1 diverged (first: mission 2, step" in out.stdout


def test_a_cut_record_is_one_clear_error_and_partial_reads_what_is_there(recorded, tmp_path):
    path, _ = recorded
    cut = tmp_path / "cut.jsonl.gz"
    data = path.read_bytes()
    cut.write_bytes(data[:len(data) // 2])
    for command in ("show", "replay"):
        out = clt(command, str(cut))
        assert out.returncode == EXIT_DATA, out.stdout + out.stderr
        (line,) = out.stderr.splitlines()
        assert line.startswith(f"clt: error: {cut}: line ") and line.endswith("(--partial uses them)")
    with pytest.raises(RecordIncomplete) as exc:
        read_record(cut)
    partial = read_record(cut, partial=True)
    assert partial.problem and f"the first {exc.value.complete_lines} lines are complete" in partial.problem
    assert len(partial.missions) >= 1 and partial.end is None
    out = clt("show", str(cut), "--partial")
    assert out.returncode == 0 and "INCOMPLETE:" in out.stdout


def test_corrupt_and_foreign_files_name_the_file_and_line(recorded, tmp_path):
    path, _ = recorded
    text = tmp_path / "notes.txt"
    text.write_text("not a record\n")
    with pytest.raises(RecordError, match=rf"^{text}: line 1: not a gzip file"):
        read_record(text)
    foreign = tmp_path / "foreign.jsonl.gz"
    with gzip.open(foreign, "wt") as f:
        f.write('{"event": "header", "format": "something-else"}\n')
    with pytest.raises(RecordError, match=rf"^{foreign}: line 1: not a clt record"):
        read_record(foreign)
    newer = tmp_path / "newer.jsonl.gz"
    rewrite(path, newer, lambda n, e: {**e, "version": 99} if n == 1 else e)
    with pytest.raises(RecordError, match="line 1: record format version 99"):
        read_record(newer)
    garbled = tmp_path / "garbled.jsonl.gz"
    with gzip.open(path, "rt") as fin, gzip.open(garbled, "wt") as fout:
        for n, line in enumerate(fin, 1):
            fout.write("{this is not json\n" if n == 7 else line)
    with pytest.raises(RecordError, match=rf"^{garbled}: line 7: corrupt: not JSON"):
        read_record(garbled)
    stray = tmp_path / "stray.jsonl.gz"
    rewrite(path, stray, lambda n, e: {"event": "step", "cmd": [], "obs": None, "done": False} if n == 2 else e)
    with pytest.raises(RecordError, match="line 2: corrupt: a step outside a mission"):
        read_record(stray)
    damaged = tmp_path / "damaged.jsonl.gz"
    data = bytearray(path.read_bytes())
    data[len(data) // 2: len(data) // 2 + 64] = bytes(64)
    damaged.write_bytes(bytes(data))
    with pytest.raises(RecordError, match=rf"^{damaged}: line \d+: "):
        read_record(damaged)


def test_a_crashed_trial_keeps_what_was_recorded(mock, tmp_path):
    path = tmp_path / "crashed.jsonl.gz"
    script = f"""
import os, sys
sys.path.insert(0, {str(PROJECT_ROOT / 'tests')!r})
from test_record import findable, run_plans
from harness.config import load_config
from harness.malmo.backends import Address
from harness.malmo.record import Recorder
from clt_world import load_world
cfg = load_config({str(PROJECT_ROOT / 'configs' / 'demo.yaml')!r})
world = load_world(cfg.clt_dir)
rec = Recorder({str(path)!r}, trial="crash")
run_plans(world, cfg, Address({mock.host!r}, {mock.port}), rec, [(findable(world, cfg),)])
rec.step(["move 1"], "", 0.0, False, True)   # a step after the last flush
os._exit(1)                                      # dies without closing the record
"""
    done = subprocess.run([sys.executable, "-c", script], cwd=PROJECT_ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 1, done.stderr
    with pytest.raises(RecordIncomplete):
        read_record(path)
    record = read_record(path, partial=True)
    assert "ends early" in record.problem or "no end event" in record.problem
    (run,) = record.runs()
    assert run.end is not None and run.end["success"]        # the run's end note was flushed
    assert len(run.missions[0].steps) == run.end["steps"]   # with every step before it


def test_record_mode_defaults_to_trials_on_malmo_and_none_on_the_mock(cfg, tmp_path):
    assert record_mode(cfg) == "none"
    assert record_mode(with_overrides(cfg, backend={"kind": "malmo"})) == "trials"
    assert record_mode(with_overrides(cfg, experiment={"record": "failures"})) == "failures"
    assert open_trial_record(cfg, tmp_path, "off") is None and not (tmp_path / "records").exists()


def test_recorded_trials_replay_on_the_mock_and_failures_mode_keeps_only_failed_ones(world, cfg, mock, tmp_path):
    from harness.experiment.recording import record_trial
    from harness.experiment.trial import MapContext, TrialSpec, run_trial

    failures = with_overrides(cfg, experiment={"record": "failures"})
    ctx = MapContext.build(failures, world, MAP)
    kept, rows = {}, {}
    for task, seed in (("dark oak boat", 3), ("lava", 0)):      # found on a later run; never found
        key = f"{task}/direct/{MAP}/{seed}"
        with client_for(mock, failures) as client:
            with record_trial(failures, tmp_path, client, key, task=task, construal="direct", map=MAP,
                              seed=seed) as recording:
                assert client.recorder.path.name.endswith(".part")   # written under a temporary name
                rows[task] = run_trial(ctx, TrialSpec(task, "direct", MAP, seed), client,
                                       observer=recording.observer).row
                recording.success = rows[task].result == "success"
            assert client.recorder is None                            # detached again
        kept[task] = recording.path
    assert rows["dark oak boat"].result == "success" and rows["lava"].result == "failure"
    assert kept["dark oak boat"] is None and not record_path(tmp_path, "dark oak boat/direct/low/3").exists()
    assert kept["lava"] == record_path(tmp_path, "lava/direct/low/0")
    assert recording.relative_to(tmp_path) == f"records/{kept['lava'].name}"
    assert sorted(p.name for p in (tmp_path / "records").iterdir()) == [kept["lava"].name]

    record = read_record(kept["lava"])
    assert record.header["meta"]["task"] == "lava" and record.header["meta"]["backend"]["kind"] == "mock"
    assert record.header["meta"]["backend"]["mock_clock"] == "stepped"
    assert record.end["success"] is False
    assert len(record.runs()) == rows["lava"].plan_runs == 5
    planning = [n.data for n in record.notes if n.kind == "planning"]
    assert len(planning) == rows["lava"].planning_sessions
    assert [n.data["sought"] for n in record.notes if n.kind == "trial_run"] == \
        json.loads(json.dumps([r.sought for r in rows["lava"].runs]))
    out = clt("replay", str(kept["lava"]))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "summary: 5 mission(s) replayed, 5 identical, 0 diverged" in out.stdout
    shown = clt("show", str(kept["lava"]))
    assert shown.returncode == 0 and "planning session 1: " in shown.stdout and "trial run 5: failure" in shown.stdout

    again = open_trial_record(failures, tmp_path, "lava/direct/low/0")
    assert not kept["lava"].exists()                               # a re-run trial's record is rewritten whole
    assert finish_record(again, True, "failures") is None and not any((tmp_path / "records").iterdir())


def test_a_trial_that_raises_keeps_its_record_with_the_error(world, cfg, mock, tmp_path):
    from harness.experiment.recording import record_trial

    failures = with_overrides(cfg, experiment={"record": "failures"})
    with client_for(mock, failures) as client, pytest.raises(RuntimeError, match="planner broke"):
        with record_trial(failures, tmp_path, client, "broken") as recording:
            run_plans(world, cfg, mock, client.recorder, [FAILING])
            raise RuntimeError("planner broke")
    record = read_record(recording.path)
    assert record.end == {"event": "end", "lines": record.end["lines"], "success": False,
                          "error": "RuntimeError: planner broke"}
    assert len(record.runs()) == 1 and record.runs()[0].end is not None


def test_clt_show_prints_the_timeline_and_draws_the_runs(recorded, tmp_path):
    path, results = recorded
    png = tmp_path / "trial.png"
    out = clt("show", str(path), "--png", str(png))
    assert out.returncode == 0, out.stderr
    found = results[0].searches[0].found[0]
    text = out.stdout
    assert text.index('[setup] comment="two plan runs"') < text.index("run 1: plan house: " + found) < text.index("run 2: plan lake: cake")
    assert f"house: found {found}" in text and "lake: NOT FOUND cake" in text
    assert "failed searches: cake @ lake" in text
    assert f"end ({results[1].end[0]:.1f}, {results[1].end[1]:.1f}): exited, failed" in text
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    only = clt("show", str(path), "--run", "2")
    assert only.returncode == 0 and "run 2: plan lake" in only.stdout and "run 1:" not in only.stdout
    bad = clt("show", str(path), "--run", "3")
    assert bad.returncode == EXIT_USAGE and "--run: 3 is not a plan run" in bad.stderr


def test_replay_says_when_the_game_refuses_the_mission_or_is_not_there(recorded, tmp_path):
    path, _ = recorded
    refused = tmp_path / "refused.jsonl.gz"

    def saved_world(n, event):
        if event.get("event") == "mission" and event["n"] == 1:
            start = event["xml"].index("<FlatWorldGenerator")
            end = event["xml"].index("/>", start) + 2
            event["xml"] = event["xml"][:start] + '<FileWorldGenerator src="/no/such/town"/>' + event["xml"][end:]
        return event

    rewrite(path, refused, saved_world)
    out = clt("replay", str(refused), "--start-timeout", "2")
    assert out.returncode == EXIT_NOT_REACHED, out.stdout + out.stderr
    assert "run 1, mission 1: DIVERGES at its start" in out.stdout and "refused to start the mission" in out.stdout
    assert "run 2, mission 2: identical" in out.stdout
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    conf = tmp_path / "quick.yaml"
    conf.write_text("backend: {connect_timeout_s: 1}\n")
    out = clt("replay", str(path), "--backend", "malmo", "--malmo", f"127.0.0.1:{port}", "--config", str(conf))
    assert out.returncode == EXIT_NO_GAME and f"no Malmo at 127.0.0.1:{port}" in out.stderr


def test_record_keys_load_from_yaml_and_bad_values_name_the_key(tmp_path):
    from harness.config import ConfigError

    conf = tmp_path / "c.yaml"
    conf.write_text("experiment: {record: failures, record_frames: true}\n")
    cfg = load_config(conf)
    assert (cfg.experiment.record, cfg.experiment.record_frames) == ("failures", True)
    conf.write_text("experiment: {record: sometimes}\n")
    with pytest.raises(ConfigError, match=r"experiment\.record: 'sometimes' is not one of none, trials, failures"):
        load_config(conf)


def test_a_closed_record_ignores_what_comes_after(tmp_path):
    path = tmp_path / "closed.jsonl.gz"
    rec = Recorder(path, trial="t")
    rec.note("before")
    rec.close(success=True)
    rec.note("after")           # e.g. a client still attached once the trial has finished its record
    rec.mission_end("quit")
    record = read_record(path)
    assert [n.kind for n in record.notes] == ["before"] and record.end["success"] is True


def test_replaying_a_free_clock_record_on_a_stepped_mock_warns(tmp_path, clt_dir):
    record = tmp_path / "free.jsonl.gz"
    env = {**os.environ, "CLT_DATA": str(clt_dir)}
    trial = subprocess.run(
        [sys.executable, "-m", "harness", "--log-level", "WARNING", "trial", "--config",
         str(PROJECT_ROOT / "configs" / "demo.yaml"), "--task", "lava", "--construal", "none", "--map", "low",
         "--seed", "0", "--set", "trial.max_plans=1", "--set", "backend.mock_clock=free",
         "--set", "mission.ms_per_tick=5", "--record", str(record)], env=env, capture_output=True, text=True,
        timeout=300)
    assert trial.returncode == 0, trial.stderr
    replay = subprocess.run([sys.executable, "-m", "harness", "replay", str(record)], env=env, capture_output=True,
                            text=True, timeout=300)
    assert "recorded on a mock with its free clock" in replay.stderr, replay.stderr


class _Clock:
    """A stand-in for the record module's clock, moved by hand."""

    def __init__(self) -> None:
        self.now = 1000.0

    def monotonic(self) -> float:
        return self.now


def test_steps_reach_the_file_once_a_second_before_the_record_is_closed(tmp_path, monkeypatch):
    from harness.malmo import record as record_module

    clock = _Clock()
    monkeypatch.setattr(record_module, "time", clock)
    path = tmp_path / "open.jsonl.gz"
    rec = Recorder(path, trial="t")
    rec.mission("<Mission/>", "token", "127.0.0.1:1", '{"XPos": 0.5}')
    rec.step(["move 1"], '{"XPos": 1.5}', 0.0, False, True)
    rec.step(["move 1"], '{"XPos": 2.5}', 0.0, False, True)
    held = read_record(path, partial=True)
    assert len(held.missions) == 1 and held.missions[0].steps == []     # steps wait for the next flush
    clock.now += record_module.FLUSH_SECONDS
    rec.step(["move 0"], '{"XPos": 3.5}', 0.0, False, True)          # a second on: this step flushes them all
    (mission,) = read_record(path, partial=True).missions              # the record is still open
    assert [s.obs["XPos"] for s in mission.steps] == [1.5, 2.5, 3.5]
    assert [s.commands for s in mission.steps] == [("move 1",), ("move 1",), ("move 0",)]
    rec.close()
