"""The sweep's bookkeeping without processes: the grid's order, which backend each worker gets,
and what is stored for a finished or a failed trial."""

from __future__ import annotations

import pytest

from harness.config import ConfigError, config_from_mapping, config_hash
from harness.experiment.store import ResultStore, trial_key
from harness.experiment.sweep import SweepSummary, _store, addresses_for, grid
from harness.experiment.trial import TrialSpec
from harness.experiment.worker import TrialResult
from results_store import trial_row


def test_the_grid_is_map_by_map_then_seed_then_task_then_construal():
    cfg = config_from_mapping({"grid": {"tasks": ["cake", "oak sign"], "maps": ["medium", "low"],
                                        "construals": ["none", "direct"], "seeds": [1, 0]}})
    specs = grid(cfg)
    assert len(specs) == 16 and len(set(specs)) == 16
    assert specs[:5] == [TrialSpec("cake", "none", "medium", 1), TrialSpec("cake", "direct", "medium", 1),
                         TrialSpec("oak sign", "none", "medium", 1), TrialSpec("oak sign", "direct", "medium", 1),
                         TrialSpec("cake", "none", "medium", 0)]
    assert [s.map for s in specs[8:9]] == ["low"]


def test_mock_workers_start_their_own_servers_and_malmo_workers_take_listed_clients():
    assert addresses_for(config_from_mapping({}), 3) == [None, None, None]
    malmo = config_from_mapping({"backend": {"kind": "malmo", "malmo": ["127.0.0.1:9000", "127.0.0.1:9001"]}},
                                source="m.yaml")
    assert addresses_for(malmo, 1) == ["127.0.0.1:9000"]
    assert addresses_for(malmo, 2) == ["127.0.0.1:9000", "127.0.0.1:9001"]
    with pytest.raises(ConfigError, match=r"3 workers need 3 Malmo clients, but backend.malmo lists 2 in m\.yaml"):
        addresses_for(malmo, 3)


def test_a_finished_trial_is_stored_as_done_and_a_failed_one_as_an_error(tmp_path):
    import sqlite3

    cfg = config_from_mapping({}, source="c.yaml")
    digest = config_hash(cfg)
    summary = SweepSummary(total=5, skipped=0)
    with ResultStore(tmp_path) as store:
        for seed, success in ((0, True), (1, False), (2, True)):
            row = trial_row("cake", "none", "low", seed, success, config_hash=digest, condition=cfg.name)
            _store(store, cfg, digest, TrialSpec("cake", "none", "low", seed), 1, TrialResult("done", row=row),
                   summary)
        for seed in (3, 4):
            _store(store, cfg, digest, TrialSpec("cake", "none", "low", seed), 3,
                   TrialResult("error", error=f"RuntimeError: boom {seed}"), summary)
        assert store.done_keys(digest) == {trial_key(digest, "cake", "none", "low", s) for s in (0, 1, 2)}
        stored = {r["seed"]: r["result"] for r in store.rows(digest)}
    assert stored == {0: "success", 1: "failure", 2: "success"}
    assert (summary.done, summary.succeeded, summary.errors) == (3, 2, 2)
    db = sqlite3.connect(tmp_path / "results.sqlite")
    errors = sorted(db.execute("SELECT seed, condition, status, attempts, error FROM trials WHERE status = 'error'"))
    db.close()
    assert errors == [(seed, cfg.name, "error", 3, f"RuntimeError: boom {seed}") for seed in (3, 4)]


def test_a_sweep_runs_only_what_is_not_stored_and_reports_as_it_goes(tmp_path, monkeypatch):
    from harness.experiment import sweep as sweep_module

    cfg = config_from_mapping({"grid": {"tasks": ["cake"], "maps": ["low"], "construals": ["none", "direct"],
                                        "seeds": [0, 1]}, "experiment": {"workers": 2}}, source="s.yaml")
    digest = config_hash(cfg)
    given = []

    def fake_local(cfg_, out, todo, addresses):
        given.append((list(todo), addresses))
        for spec in todo:
            if spec.seed == 1 and spec.construal == "direct":
                yield spec, 3, TrialResult("error", error="RuntimeError: boom")
            else:
                row = trial_row(spec.task, spec.construal, spec.map, spec.seed, spec.construal == "none",
                                config_hash=digest, condition=cfg.name)
                yield spec, 1, TrialResult("done", row=row)

    monkeypatch.setattr(sweep_module, "_run_local", fake_local)
    started, progress = [], []
    first = sweep_module.run_sweep(cfg, tmp_path, on_start=lambda s: started.append((s.total, s.skipped)),
                                   progress=lambda s: progress.append((s.done, s.errors)))
    assert started == [(4, 0)] and progress == [(1, 0), (2, 0), (3, 0), (3, 1)]
    assert (first.total, first.skipped, first.done, first.succeeded, first.errors) == (4, 0, 3, 2, 1)
    assert first.wall_s > 0
    assert given[0][1] == [None, None]                       # two workers, each starting its own mock
    again = sweep_module.run_sweep(cfg, tmp_path, workers=1)
    assert (again.total, again.skipped, again.done, again.errors) == (4, 3, 0, 1)
    assert [s for s in given[1][0]] == [TrialSpec("cake", "direct", "low", 1)] and given[1][1] == [None]
    given.clear()
    monkeypatch.setattr(sweep_module, "grid", lambda c: [])
    assert sweep_module.run_sweep(cfg, tmp_path).total == 0 and given == []      # nothing to run: no workers
