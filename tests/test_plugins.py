"""Registries from outside the package: a toy construal method (tests/plugins/toy_construal.py)
registered by a config's ``plugins:`` runs in a trial, in a sweep's worker processes on real mock
servers, and shows in the report; names no registry holds are refused, naming field and value."""

from __future__ import annotations

import csv
import json
import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from harness import PROJECT_ROOT
from harness.config import ConfigError, config_from_mapping, load_config
from harness.registry import CONSTRUAL_METHODS, MAPS, MOTIONS

PLUGINS = Path(__file__).parent / "plugins"
DEMO = PROJECT_ROOT / "configs" / "demo.yaml"


def toy_config(tmp_path: Path) -> Path:
    path = tmp_path / "toy.yaml"
    path.write_text(f"extends: {DEMO}\nname: toy\nplugins: [toy_construal]\n"
                    "grid: {maps: [low], tasks: [oak sign], construals: [none, toy], seeds: [0]}\n", encoding="utf-8")
    return path


def clt(*args, timeout=600):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(PLUGINS), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "harness", "--log-level", "WARNING", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=env, cwd=PROJECT_ROOT)


# -- refused names ----------------------------------------------------------------------------------

@pytest.mark.parametrize("data, field, value, registry", [
    ({"grid": {"construals": ["none", "toy_unknown"]}}, "grid.construals[1]", "toy_unknown", CONSTRUAL_METHODS),
    ({"grid": {"maps": ["low", "huge"]}}, "grid.maps[1]", "huge", MAPS),
    ({"agent": {"motion": "fly"}}, "agent.motion", "fly", MOTIONS),
])
def test_an_unregistered_name_is_refused_naming_field_value_and_the_registered(data, field, value, registry):
    with pytest.raises(ConfigError) as caught:
        config_from_mapping(data, "cond.yaml")
    message = str(caught.value)
    assert message.startswith(f"cond.yaml: {field}: {value!r} is not a registered {registry.kind}")
    assert f"(registered: {', '.join(registry.names())};" in message
    for name in registry.builtins():
        assert name in message


def test_a_plugin_that_cannot_be_imported_is_refused_naming_it():
    with pytest.raises(ConfigError, match=r"cond.yaml: plugins\[1\]: plugin module 'no_such_plugin_here' cannot be "
                                          r"imported"):
        config_from_mapping({"plugins": ["json", "no_such_plugin_here"]}, "cond.yaml")


def test_a_plugin_may_not_register_a_name_again(tmp_path, monkeypatch):
    (tmp_path / "shadowing_plugin.py").write_text(
        "from harness.construal import ConstrualMethod\n"
        "from harness.registry import CONSTRUAL_METHODS\n"
        "CONSTRUAL_METHODS.register(ConstrualMethod('none', None, lambda p: (0.0,), label='x', colour='red'))\n",
        encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(ConfigError, match=r"cond.yaml: plugins\[0\]: plugin module 'shadowing_plugin' failed as it "
                                          r"was imported: ValueError: construal method 'none' is registered already"):
        config_from_mapping({"plugins": ["shadowing_plugin"]}, "cond.yaml")
    assert CONSTRUAL_METHODS.get("none").label == "none"


def test_the_default_grid_is_the_builtin_entries_whatever_a_plugin_registers(monkeypatch, tmp_path):
    monkeypatch.syspath_prepend(str(PLUGINS))
    cfg = load_config(toy_config(tmp_path))
    assert "toy" in CONSTRUAL_METHODS.names()
    assert cfg.grid.construals == ("none", "toy")
    assert config_from_mapping({}).grid.construals == ("none", "direct", "similarity", "clustering")
    assert config_from_mapping({}).grid.maps == ("low", "medium", "high")


def test_a_set_override_may_name_what_the_files_plugins_register(monkeypatch, tmp_path):
    monkeypatch.syspath_prepend(str(PLUGINS))
    cfg = load_config(toy_config(tmp_path), ["grid.construals=[toy]"])
    assert cfg.grid.construals == ("toy",)


# -- the toy method end to end -----------------------------------------------------------------------

def test_a_trial_runs_the_toy_method_through_the_python_api(monkeypatch, tmp_path, world, mock):
    from harness.agent.session import client_for
    from harness.experiment.trial import MapContext, TrialSpec, run_trial

    monkeypatch.syspath_prepend(str(PLUGINS))
    cfg = load_config(toy_config(tmp_path))
    toy = sys.modules["toy_construal"]
    toy.CALLS.clear()
    ctx = MapContext.build(cfg, world, "low")
    with client_for(mock, cfg) as client:
        row = run_trial(ctx, TrialSpec("oak sign", "toy", "low", 0), client).row
    assert row.construal == "toy" and row.plan_runs >= 1
    assert {level for level, _ in toy.CALLS} == {0, 1}            # both its levels, from its own function
    assert len(toy.CALLS) == 2 * row.planning_sessions
    assert {r.level for r in row.runs if not r.no_plan} <= {0, 1}


def test_a_sweep_in_worker_processes_and_its_report_show_the_toy_method(tmp_path):
    config, out = toy_config(tmp_path), tmp_path / "out"
    swept = clt("sweep", "--config", config, "--out", out, "--workers", 2, "--backend", "mock", "--no-progress")
    assert swept.returncode == 0, swept.stderr
    db = sqlite3.connect(f"file:{out / 'results.sqlite'}?mode=ro", uri=True)
    try:
        stored = {c: (s, json.loads(r)) for c, s, r in db.execute("SELECT construal, status, row FROM trials")}
    finally:
        db.close()
    assert sorted(stored) == ["none", "toy"]
    assert all(status == "done" for status, _ in stored.values())
    assert stored["toy"][1]["construal"] == "toy" and stored["toy"][1]["plan_runs"] >= 1

    reported = clt("report", out, "--out", tmp_path / "report")
    assert reported.returncode == 0, reported.stderr
    assert "toy everywhere" in reported.stdout.lower()                # Table 4's row, by its registered label
    with open(tmp_path / "report" / "figure5_success_by_map.csv", encoding="utf-8") as f:
        figure5 = {r["Construal Method"]: r for r in csv.DictReader(f)}
    assert list(figure5) == ["none", "toy"] and figure5["toy"]["low"] != ""    # its Figure 5 bar's value
    with open(tmp_path / "report" / "table4_by_construal.csv", encoding="utf-8") as f:
        table4 = [r["Construal Method"] for r in csv.DictReader(f)]
    assert table4 == ["none", "toy"]
    assert "toy everywhere" in (tmp_path / "report" / "report.md").read_text(encoding="utf-8")


def test_a_trial_on_the_command_line_takes_the_toy_method(tmp_path):
    done = clt("trial", "--config", toy_config(tmp_path), "--task", "oak sign", "--construal", "toy", "--map", "low",
               "--seed", "0", "--backend", "mock")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["construal"] == "toy"
    refused = clt("trial", "--config", toy_config(tmp_path), "--task", "oak sign", "--construal", "toi", "--map",
                  "low", "--seed", "0")
    assert refused.returncode != 0
    assert "--construal: 'toi' is not a registered construal method (registered: none, direct, similarity, " \
           "clustering, toy;" in refused.stderr
