"""Trials end to end on real mock servers: construe, plan, run missions, learn, re-plan."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from harness import PROJECT_ROOT
from harness.agent.session import client_for
from harness.config import load_config, with_overrides
from harness.construal import Beliefs, Knowledge
from harness.experiment.row import comparable
from harness.experiment.trial import MapContext, TrialSpec, run_trial

DEMO = PROJECT_ROOT / "configs" / "demo.yaml"
PAPER = PROJECT_ROOT / "configs" / "paper.yaml"
METHODS = ("none", "direct", "similarity", "clustering")


@pytest.fixture(scope="module")
def demo():
    return load_config(DEMO)


@pytest.fixture(scope="module")
def low(demo, world):
    return MapContext.build(demo, world, "low")


def trial(ctx, address, task, construal, seed, **kw):
    with client_for(address, ctx.cfg) as client:
        return run_trial(ctx, TrialSpec(task, construal, ctx.map_name, seed), client, **kw)


def check_row_adds_up(row):
    assert row.plan_runs == len(row.runs) <= 5
    assert row.ticks == sum(r.ticks for r in row.runs) > 0
    assert row.distance_cm == sum(r.distance_cm for r in row.runs)
    assert row.no_plan_runs == sum(1 for r in row.runs if r.no_plan)
    assert row.last_plan == row.runs[-1].sought
    for before, after in zip(row.runs, row.runs[1:]):
        assert after.start == before.end          # each run starts where the last search ended


@pytest.mark.parametrize("construal", METHODS)
def test_each_construal_finds_the_dark_oak_boat(low, mock, construal):
    row = trial(low, mock, "dark oak boat", construal, 3).row
    assert row.result == "success", row.runs
    last = row.runs[-1]
    assert last.outcome == "success" and last.not_found == ()
    assert set(last.found) == {i for _, items in last.sought for i in items}
    assert all(r.outcome == "failure" for r in row.runs[:-1])
    assert row.construal == construal and row.map == "low" and row.seed == 3 and row.condition == "demo"
    check_row_adds_up(row)


def test_a_task_that_is_nowhere_stops_after_max_plans(low, mock):
    row = trial(low, mock, "lava", "similarity", 0).row      # lava is never drawn and has no recipe
    assert row.result == "failure"
    assert row.plan_runs == low.cfg.trial.max_plans == 5
    assert all(r.outcome == "failure" and r.not_found for r in row.runs)
    check_row_adds_up(row)


def test_without_any_prediction_each_session_searches_one_seeded_random_location(low, mock):
    k = low.knowledge
    empty = Beliefs.empty(k.items, k.locations)
    blind = Knowledge(k.items, k.locations, {0: empty, 1: empty, 2: empty}, k.distances, k.vectors,
                      k.vector_source, k.missing_vectors)
    cfg = with_overrides(low.cfg, trial={"max_plans": 4})
    ctx = MapContext.build(cfg, low.world, "low", knowledge=blind)
    rows = [trial(ctx, mock, "lava", "none", seed).row for seed in (5, 5, 6)]
    row = rows[0]
    assert row.planning_sessions == row.plan_runs == row.no_plan_runs == 4
    assert all(r.no_plan and len(r.sought) == 1 and r.sought[0][1] == ("lava",) for r in row.runs)
    assert {r.sought[0][0] for r in row.runs} <= set(k.locations)
    assert [r.sought for r in rows[1].runs] == [r.sought for r in row.runs]       # repeatable
    assert [r.sought for r in rows[2].runs] != [r.sought for r in row.runs]       # another seed, another draw


def test_plans_per_replan_runs_several_plans_per_session(low, mock):
    cfg = with_overrides(low.cfg, trial={"plans_per_replan": 3, "max_plans": 5})
    ctx = MapContext.build(cfg, low.world, "low", knowledge=low.knowledge)
    row = trial(ctx, mock, "lava", "similarity", 1).row
    assert row.plan_runs == 5 and row.planning_sessions == 2
    assert len({r.sought for r in row.runs[:3]}) == 3            # three distinct plans in one session


def test_the_same_command_twice_gives_the_same_row_but_wall_clock(clt_dir):
    cmd = [sys.executable, "-m", "harness", "--log-level", "WARNING", "trial", "--config", str(PAPER),
           "--backend", "mock", "--motion", "teleport", "--set", "trial.max_plans=4", "--task", "cake",
           "--construal", "clustering", "--map", "low", "--seed", "2"]
    rows = []
    for _ in range(2):
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env={**os.environ, "CLT_DATA": str(clt_dir)})
        assert proc.returncode == 0, proc.stderr
        rows.append(json.loads(proc.stdout))
    a, b = rows
    assert comparable(a) == comparable(b)
    assert a["expansion"] == "authors" and a["identification"] == "type" and a["negative_facts"] == "observation"
    assert a["plan_runs"] >= 1 and a["runs"][0]["ticks"] > 0


def test_clt_trial_prints_the_row_narrates_and_draws(tmp_path, clt_dir):
    png = tmp_path / "trial.png"
    proc = subprocess.run(
        [sys.executable, "-m", "harness", "--log-level", "WARNING", "trial", "--config", str(DEMO),
         "--task", "dark oak boat", "--construal", "direct", "--map", "low", "--seed", "3", "-v", "--png", str(png)],
        capture_output=True, text=True, timeout=300, env={**os.environ, "CLT_DATA": str(clt_dir)})
    assert proc.returncode == 0, proc.stderr
    row = json.loads(proc.stdout)
    assert row["task"] == "dark oak boat" and row["result"] == "success"
    assert "planning session 1" in proc.stderr and "level 0 depth 0: needs dark oak boat" in proc.stderr
    assert f"run {row['plan_runs']}: " in proc.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_clt_trial_refuses_an_unknown_task_with_a_suggestion(clt_dir):
    proc = subprocess.run(
        [sys.executable, "-m", "harness", "trial", "--config", str(DEMO), "--task", "dark oak bote",
         "--construal", "none", "--map", "low", "--seed", "0"],
        capture_output=True, text=True, timeout=120, env={**os.environ, "CLT_DATA": str(clt_dir)})
    assert proc.returncode == 2
    assert "'dark oak bote' is not an item of truth.xlsx" in proc.stderr and "dark oak boat" in proc.stderr


def test_the_authors_lookup_and_astar_run_a_trial_end_to_end(world, mock):
    """Their get_loc files sightings under locations off the map too: the trial keeps them as
    observations and plans on without them; their A* routes change how far the agent walks."""
    paper = with_overrides(load_config(PAPER), backend={"kind": "mock"}, agent={"motion": "teleport"},
                           trial={"max_plans": 3})
    outcomes = {}
    for lookup, astar in (("map", "ours"), ("authors", "ours"), ("authors", "authors")):
        cfg = with_overrides(paper, agent={"location_lookup": lookup, "astar": astar})
        ctx = MapContext.build(cfg, world, "low")
        outcomes[lookup, astar] = out = trial(ctx, mock, "cake", "similarity", 0)
        seen = set().union(*(r.sightings for r in out.results))
        assert out.row.observations == len(seen) > 0
        check_row_adds_up(out.row)
        off_map = {loc for _, loc in seen} - set(ctx.knowledge.locations)
        assert bool(off_map) == (lookup == "authors"), off_map
    assert outcomes["authors", "authors"].row.distance_cm != outcomes["authors", "ours"].row.distance_cm
