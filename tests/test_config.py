"""Config files load into frozen dataclasses; every mistake names file, key path and value."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from harness import PROJECT_ROOT
from harness.config import PAPER_TASKS, ConfigError, check_tasks, config_from_mapping, load_config, with_overrides


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "exp.yaml"
    p.write_text(text)
    return p


def test_shipped_configs_load():
    paper = load_config(PROJECT_ROOT / "configs" / "paper.yaml")
    assert paper.grid.tasks == PAPER_TASKS and len(paper.grid.tasks) == 10
    assert paper.grid.maps == ("low", "medium", "high")
    assert paper.grid.construals == ("none", "direct", "similarity", "clustering")
    assert paper.grid.seeds == tuple(range(10))
    assert paper.trial.max_plans == 20
    assert paper.construal.similarity_thresholds == (0.0, 0.8, 1.0)
    assert paper.construal.direct_hops == (0, 1, 2)
    demo = load_config(PROJECT_ROOT / "configs" / "demo.yaml")
    n_demo = len(demo.grid.tasks) * len(demo.grid.maps) * len(demo.grid.construals) * len(demo.grid.seeds)
    assert n_demo <= 100          # make demo runs in about a minute
    with pytest.raises(dataclasses.FrozenInstanceError):
        demo.grid.maps = ("high",)


def test_shipped_tasks_are_items(world):
    for name in ("paper.yaml", "demo.yaml"):
        check_tasks(load_config(PROJECT_ROOT / "configs" / name), list(world.items))


@pytest.mark.parametrize("text, message", [
    ("grid:\n  maps: [low, medium, huge]\n", r"exp\.yaml: grid\.maps\[2\]: 'huge' is not a registered map complexity \(registered: low, medium, "
     r"high;"),
    ("grid:\n  seeds: [1, two]\n", r"exp\.yaml: grid\.seeds\[1\]: 'two' should be an integer"),
    ("trial:\n  max_plans: 0\n", r"exp\.yaml: trial\.max_plans: 0 is below the minimum 1"),
    ("trial:\n  max_plan: 3\n", r"exp\.yaml: trial\.max_plan: unknown key \(did you mean 'max_plans'\?\)"),
    ("colour: red\n", r"exp\.yaml: colour: unknown key"),
    ("trial: 5\n", r"exp\.yaml: trial: 5 should be a mapping"),
    ("construal:\n  similarity_thresholds: 0.8\n", r"construal\.similarity_thresholds: 0\.8 should be a list"),
    ("agent:\n  motion: fly\n", r"agent\.motion: 'fly' is not a registered motion \(registered: continuous, teleport;"),
    ("grid:\n  seeds: []\n", r"grid\.seeds: must not be empty"),
    ("mission:\n  ms_per_tick: true\n", r"mission\.ms_per_tick: True should be an integer"),
    ("backend:\n  kind: mock\n  read_timeout_s: -1\n", r"backend\.read_timeout_s: -1\.0 must be greater than 0"),
    ("grid: [1, 2\n", r"exp\.yaml: not valid YAML \(line 2"),
    ("knowledge:\n  timeout_s: .inf\n", r"knowledge\.timeout_s: inf is not a finite number"),
    ("construal:\n  similarity_thresholds: [0.5, .nan]\n", r"construal\.similarity_thresholds\[1\]: nan is not a finite"),
    ("construal:\n  direct_hops: [0, 1, 5]\n", r"construal\.direct_hops\[2\]: 5 hops, but the authors' level tables"),
    ("knowledge:\n  vectors: numberbatch\n", r"knowledge\.vectors_path: must name numberbatch"),
    ("knowledge:\n  requests_per_minute: 5000\n", r"knowledge\.requests_per_minute: 5000 is more than .*3600"),
    ("knowledge:\n  conceptnet_url: api.conceptnet.io\n", r"knowledge\.conceptnet_url: 'api\.conceptnet\.io' is not an http"),
    ("mission:\n  world: file\n", r"mission\.world_file: must name the saved town map"),
    ("backend:\n  malmo: [localhost]\n", r"backend\.malmo\[0\]: 'localhost' is not host:port"),
    ("trial:\n  max_plans: 3\nname: x\ntrial:\n  max_plans: 5\n",
     r"exp\.yaml: line 4: duplicate key 'trial' \(first given on line 1\); keep one of them"),
    ("agent:\n  motion: teleport\n  route: listed\n  motion: continuous\n",
     r"exp\.yaml: line 4: duplicate key 'motion' \(first given on line 2\)"),
    ("grid:\n  tasks: [{a: 1, a: 2}]\n", r"exp\.yaml: line 2: duplicate key 'a'"),
])
def test_errors_name_file_key_and_value(tmp_path, text, message):
    with pytest.raises(ConfigError, match=message):
        load_config(write(tmp_path, text))


def test_missing_file():
    with pytest.raises(ConfigError, match="nope.yaml: no such config file"):
        load_config("nope.yaml")


def test_unknown_task_suggests_the_nearest(world):
    cfg = config_from_mapping({"grid": {"tasks": ["cake", "jungle fence gat"]}}, source="x.yaml")
    with pytest.raises(ConfigError, match=r"x\.yaml: grid\.tasks\[1\]: 'jungle fence gat' .*'jungle fence gate'"):
        check_tasks(cfg, list(world.items))


def test_relative_paths_resolve_against_the_config_file(tmp_path, monkeypatch):
    monkeypatch.delenv("CLT_DATA", raising=False)
    sub = tmp_path / "configs"
    sub.mkdir()
    p = sub / "c.yaml"
    p.write_text("data:\n  clt_dir: ../data\nexperiment:\n  out: ../out\n")
    cfg = load_config(p)
    assert cfg.clt_dir == (tmp_path / "data").resolve()
    assert cfg.experiment.out == (tmp_path / "out").resolve()


def test_clt_data_environment_overrides(tmp_path, monkeypatch):
    monkeypatch.setenv("CLT_DATA", str(tmp_path))
    cfg = config_from_mapping({"data": {"clt_dir": "/elsewhere"}})
    assert cfg.clt_dir == tmp_path.resolve()


def test_defaults_are_the_papers():
    cfg = config_from_mapping({})
    assert cfg.trial.max_plans == 20 and cfg.agent.search_seconds == 60.0
    assert cfg.mission.time_limit_ms == 600_000


def test_overrides_are_checked_together_too():
    cfg = config_from_mapping({})
    with pytest.raises(ConfigError, match=r"mission\.world_file: must name"):
        with_overrides(cfg, mission={"world": "file"})


def test_default_caches_and_results_do_not_depend_on_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cfg = config_from_mapping({})
    for p in (cfg.knowledge.cache, cfg.knowledge.vectors_cache, cfg.experiment.out):
        assert p.is_absolute() and PROJECT_ROOT in p.parents


# ----------------------------------------------------------------------------- extends and --set

def test_extends_merges_key_by_key_and_paths_stay_relative_to_their_own_file(tmp_path):
    from harness.config import config_hash, load_config

    base_dir = tmp_path / "base"
    base_dir.mkdir()
    (base_dir / "base.yaml").write_text("name: base\ntrial: {max_plans: 7, scoring: authors}\n"
                                        "knowledge: {cache: cache.sqlite}\n", encoding="utf-8")
    child = tmp_path / "child.yaml"
    child.write_text("extends: base/base.yaml\ntrial: {max_plans: 3}\n", encoding="utf-8")
    cfg = load_config(child)
    assert cfg.trial.max_plans == 3 and cfg.trial.scoring == "authors"
    assert cfg.knowledge.cache == (base_dir / "cache.sqlite").resolve()
    assert cfg.name == "child"                   # a name is not inherited
    assert config_hash(cfg) != config_hash(load_config(base_dir / "base.yaml"))


def test_set_overrides_any_key_and_names_itself_in_errors(tmp_path):
    from harness.config import ConfigError, load_config

    cfg = load_config(PROJECT_ROOT / "configs" / "demo.yaml", ["trial.max_plans=9", "grid.seeds=[3, 4]",
                                                              "construal.similarity_thresholds=[0.5, 0.8, 1.0]"])
    assert cfg.trial.max_plans == 9 and cfg.grid.seeds == (3, 4)
    assert cfg.construal.similarity_thresholds == (0.5, 0.8, 1.0)
    for bad, message in [("trial.max_plan=9", "--set trial.max_plan=9: trial.max_plan: unknown key (did you mean "
                                              "'max_plans'?)"),
                         ("trial.max_plans=many", "--set trial.max_plans=many: trial.max_plans: 'many' should be"),
                         ("trial.max_plans=0", "--set trial.max_plans=0: trial.max_plans: 0 is below the minimum"),
                         ("max_plans", "--set max_plans: should be KEY=VALUE")]:
        with pytest.raises(ConfigError) as err:
            load_config(PROJECT_ROOT / "configs" / "demo.yaml", [bad])
        assert str(err.value).startswith(message), str(err.value)


def test_extends_errors_name_the_file(tmp_path):
    from harness.config import ConfigError, load_config

    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("extends: b.yaml\n", encoding="utf-8")
    b.write_text("extends: a.yaml\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="extend each other in a loop"):
        load_config(a)
    (tmp_path / "c.yaml").write_text("extends: missing.yaml\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"c.yaml: extends: 'missing.yaml': no such config file"):
        load_config(tmp_path / "c.yaml")


def test_every_shipped_condition_loads_and_differs_from_the_paper_where_it_says():
    from harness.config import config_hash, load_config

    configs = PROJECT_ROOT / "configs"
    paper = load_config(configs / "paper.yaml")
    conditions = {p.stem: load_config(p) for p in configs.glob("*.yaml")}
    assert len({c.name for c in conditions.values()}) == len(conditions)
    assert len({config_hash(c) for c in conditions.values()}) == len(conditions)
    assert conditions["paper_ppr3"].trial.plans_per_replan == 3 and conditions["paper_ppr5"].trial.plans_per_replan == 5
    assert conditions["paper_shortest_route"].agent.route == "shortest"
    assert conditions["paper_text_thresholds"].construal.similarity_thresholds == (0.5, 0.8, 1.0)
    text = conditions["paper_text"]
    assert (text.trial.scoring, text.trial.expansion, text.agent.identification) == ("paper", "paper", "narrowed")
    assert paper.grid == text.grid


def test_the_demo_is_the_papers_condition_at_one_seed_on_the_mock():
    from harness.config import resolved_settings

    paper = resolved_settings(load_config(PROJECT_ROOT / "configs" / "paper.yaml"))
    demo = resolved_settings(load_config(PROJECT_ROOT / "configs" / "paper_demo.yaml"))
    differs = {f"{section}.{key}" for section, values in paper.items() if isinstance(values, dict)
               for key in values if demo[section][key] != values[key]}
    assert differs == {"grid.seeds", "agent.motion", "backend.kind", "experiment.out", "experiment.workers"}
    assert demo["grid"]["seeds"] == [0] and demo["trial"]["max_plans"] == 20     # the first seed, not a chosen one


def test_a_built_in_condition_is_found_by_name():
    """``--config paper_demo``: the shipped condition (package data), the same as its file."""
    by_path = load_config(PROJECT_ROOT / "configs" / "paper_demo.yaml")
    for name in ("paper_demo", "paper_demo.yaml"):
        assert load_config(name) == by_path
    assert load_config("paper_demo").experiment.out == by_path.experiment.out


def test_a_missing_config_lists_the_built_in_ones(tmp_path):
    with pytest.raises(ConfigError, match=r"papr_demo: no such config file \(or built-in condition: demo, paper, "
                                          r"paper_demo, "):
        load_config("papr_demo")
    with pytest.raises(ConfigError, match=r"no such config file"):
        load_config(tmp_path / "paper_demo")        # a path is a path, never a built-in name
