"""``clt mission``: writes a valid mission, validates any file, refuses bad input in one line."""

from __future__ import annotations

import subprocess
import sys

import pytest
from mission_xml_parse import find, parse

from clt_world.malmo_types import schema_dir
from harness import PROJECT_ROOT
from harness.cli import main
from mission_xml import validate_mission

DEMO = PROJECT_ROOT / "configs" / "demo.yaml"


def clt(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True,
                          cwd=PROJECT_ROOT, timeout=120)


def test_writes_a_valid_mission_the_same_in_every_process(tmp_path):
    out = tmp_path / "m.xml"
    args = ("mission", "--config", str(DEMO), "--map", "medium", "--task", "cake", "--seed", "3", "--plan", "2")
    done = clt(*args, "-o", str(out))
    assert done.returncode == 0, done.stderr
    data = out.read_bytes()
    validate_mission(data)
    assert find(parse(data), "m:About/m:Summary").text == "CLT trial: task cake, map medium, seed 3, plan 2"
    again = clt(*args)  # a new process (another hash seed) writing to stdout
    assert again.returncode == 0 and again.stdout.encode("utf-8") == data


def test_validate_reports_valid_and_invalid_files(tmp_path, capsys):
    good = PROJECT_ROOT.parent / "shared" / "malmo" / "missions" / "cliffwalking.xml"
    assert main(["mission", "--validate", str(good)]) == 0
    xsd = schema_dir() / "Mission.xsd"
    assert capsys.readouterr().out.strip() == f"{good}: valid Malmo mission (judged by {xsd})"
    bad = tmp_path / "bad.xml"
    bad.write_text(good.read_text(encoding="utf-8").replace("<Weather>clear</Weather>", "<Weather>sunny</Weather>"))
    assert main(["mission", "--validate", str(bad)]) == 4
    err = capsys.readouterr().err
    assert err.startswith(f"clt: error: {bad}: invalid against {xsd}: line 18: ") and err.count("\n") == 1
    assert "'sunny' is not an element of the set" in err


def _error(argv: list[str], capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith("clt: error: ")
    return err.removeprefix("clt: error: ")


@pytest.mark.parametrize("extra, message", [
    (["--task", "caek"], "--task: 'caek' is not an item of truth.xlsx (did you mean 'cake'?)"),
    (["--task", "Cake"], "--task: 'Cake' is not an item of truth.xlsx (did you mean 'cake'?)"),
    (["--at", "9999,9999"], "--at: '9999,9999' is outside the town (x -7..229, z 587..797); give a point inside it"),
    (["--map", "huge"], "--map: 'huge' is not a registered map complexity (registered: low, medium, high; a plugin "
                        "module listed under plugins: registers more)"),
    (["--seed", "three"], "--seed: 'three' is not an integer"),
    (["--at", "1,2,3"], "--at: '1,2,3' should be X,Z (two numbers, e.g. 42.5,700)"),
    (["--at", "1,nan"], "--at: '1,nan' should be two finite numbers"),
    (["--plan", "x"], "--plan: 'x' is not an integer"),
])
def test_bad_flags_are_one_clear_line(extra, message, capsys):
    argv = {"--map": "low", "--task": "cake", "--seed": "1"}
    argv.update(dict(zip(extra[::2], extra[1::2])))
    assert _error(["mission", *[v for kv in argv.items() for v in kv]], capsys) == message


def test_missing_flags_unwritable_output_and_config_problems(tmp_path, capsys):
    assert _error(["mission", "--map", "low", "--task", "cake"], capsys) == \
        "--seed is required to write a mission (or use --validate FILE)"
    out = tmp_path / "no" / "such" / "dir.xml"
    assert _error(["mission", "--map", "low", "--task", "cake", "--seed", "1", "-o", str(out)], capsys) == \
        f"-o: cannot write '{out}': No such file or directory"
    cfg = tmp_path / "file.yaml"
    cfg.write_text("mission:\n  world: file\n")
    assert _error(["mission", "--config", str(cfg), "--map", "low", "--task", "cake", "--seed", "1"], capsys) == \
        f"{cfg}: mission.world_file: must name the saved town map (FileWorldGenerator src) when mission.world is 'file'"
    cfg.write_text("mission:\n  world: saved\n")
    assert _error(["mission", "--config", str(cfg), "--map", "low", "--task", "cake", "--seed", "1"], capsys) == \
        f"{cfg}: mission.world: 'saved' is not one of built, file"
    assert _error(["mission", "--validate", str(tmp_path / "absent.xml")], capsys) == \
        f"--validate: cannot read '{tmp_path / 'absent.xml'}': No such file or directory"


def test_a_start_in_a_blocked_cell_is_said_to_be_moved_and_by_how_much(capsys, caplog):
    import logging
    import math

    with caplog.at_level(logging.WARNING, logger="harness.commands"):
        assert main(["mission", "--map", "low", "--task", "cake", "--seed", "1", "--at", "7.5,719.5"]) == 0
    placement = find(parse(capsys.readouterr().out.encode("utf-8")), "m:AgentSection/m:AgentStart/m:Placement")
    x, z = float(placement.get("x")), float(placement.get("z"))
    assert (x, z) != (7.5, 719.5)
    assert (f"--at: (7.5, 719.5) is not a free maze cell; moved {math.dist((7.5, 719.5), (x, z)):.2f} blocks "
            f"to ({x:.2f}, {z:.2f})") in caplog.text
    with caplog.at_level(logging.WARNING, logger="harness.commands"):
        caplog.clear()
        assert main(["mission", "--map", "low", "--task", "cake", "--seed", "1", "--at", f"{x},{z}"]) == 0
    assert "moved" not in caplog.text                      # a free point is used as given
