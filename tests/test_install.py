"""``pip install .`` gives a working ``clt`` outside the checkout (``make test-install``).

The package is installed for real (a wheel, not editable) into a fresh virtualenv, from a copy of
the working tree (so the build writes nothing into the checkout), and every command runs from a
folder outside the checkout with nothing on ``PYTHONPATH``: the checkout cannot shadow the
installed package, and the project's editable finder (in ``.venv``) is not in the new
virtualenv. pip may take the dependencies' wheels from its cache or the configured indexes.
"""

from __future__ import annotations

import json
import os
import shutil
import sqlite3
import subprocess
import venv
from pathlib import Path

import pytest

from harness import PROJECT_ROOT, __version__

pytestmark = pytest.mark.slow

#: What a fresh clone holds (the copy leaves out the local virtualenv, caches and results).
_LOCAL = shutil.ignore_patterns(".git", ".venv", ".cache", "results", "build", "*.egg-info", "__pycache__",
                                ".pytest_cache", ".hypothesis", ".mutation", "mutants")


@pytest.fixture(scope="module")
def installed(tmp_path_factory, clt_dir):
    """(the virtualenv's bin folder, a working folder outside the checkout, the environment)."""
    base = tmp_path_factory.mktemp("install")
    source = base / "source"
    shutil.copytree(PROJECT_ROOT, source, symlinks=True, ignore=_LOCAL)
    env_dir = base / "venv"
    venv.EnvBuilder(with_pip=True, clear=True).create(env_dir)
    bin_dir = env_dir / "bin"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env.update(PYTHONNOUSERSITE="1", CLT_DATA=str(clt_dir), PATH=f"{bin_dir}{os.pathsep}{env.get('PATH', '')}",
               HOME=str(base), XDG_CACHE_HOME=str(base / "cache"))
    env["MALMO_XSD_PATH"] = os.environ.get("MALMO_XSD_PATH") or str(PROJECT_ROOT.parent / "shared" / "malmo" / "Schemas")
    work = base / "work"
    work.mkdir()
    pip = subprocess.run([str(bin_dir / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                          str(source)], cwd=work, env={**env, "HOME": os.environ.get("HOME", str(base))},
                         capture_output=True, text=True, timeout=1800)
    assert pip.returncode == 0, pip.stderr[-4000:]
    shutil.rmtree(source)         # nothing of the checkout is left to fall back on
    return bin_dir, work, env


def run(installed, *argv: str, timeout: float = 600) -> subprocess.CompletedProcess:
    bin_dir, work, env = installed
    done = subprocess.run([str(bin_dir / argv[0]), *argv[1:]], cwd=work, env=env, capture_output=True, text=True,
                          timeout=timeout)
    assert done.returncode == 0, f"{' '.join(argv)} exited {done.returncode}:\n{done.stderr[-4000:]}"
    return done


def test_the_packages_are_the_installed_ones(installed):
    """Not the checkout, not an editable install: the files sit in the virtualenv's site-packages,
    and so does the data they read."""
    bin_dir, _work, _env = installed
    probe = ("import json, harness, clt_world, mission_xml, mock_minecraft, harness.places as p, clt_world.paths as c\n"
             "print(json.dumps([harness.__file__, clt_world.__file__, mission_xml.__file__, mock_minecraft.__file__,"
             " str(p.BUILTIN_CONFIGS), str(c.PROJECT_DATA), c.source_checkout()]))")
    *files, checkout = json.loads(run(installed, "python", "-c", probe).stdout)
    site = bin_dir.parent / "lib"
    assert checkout is None
    assert all(Path(f).is_relative_to(site) for f in files), files
    assert not any(Path(f).is_relative_to(PROJECT_ROOT) for f in files)
    data = Path(files[-1])
    assert {"exit_markers.yaml", "town_palette.yaml", "clt-planning.sha256"} <= {p.name for p in data.iterdir()}
    assert {"paper.yaml", "paper_demo.yaml"} <= {p.name for p in Path(files[-2]).iterdir()}


def test_version(installed):
    assert run(installed, "clt", "--version").stdout.strip() == f"clt {__version__}"


def test_mission(installed):
    """The mission builder reads the palette, exits and hazards from the installed data and
    validates against MALMO_XSD_PATH."""
    _bin, work, _env = installed
    run(installed, "clt", "mission", "--config", "paper_demo", "--task", "cake", "--map", "low", "--seed", "0",
        "-o", "mission.xml")
    xml = (work / "mission.xml").read_text(encoding="utf-8")
    assert xml.startswith("<?xml") and "<AgentQuitFromReachingPosition>" in xml and 'name="block_obs"' in xml


def test_a_trial_and_a_sweep_of_it_then_its_report(installed):
    """``clt trial`` on the built-in demo condition against a mock the installed package starts;
    the same trial as a one-trial sweep gives the same row, and ``clt report`` reports it."""
    _bin, work, _env = installed
    trial = ("--config", "paper_demo", "--task", "cake", "--construal", "none", "--map", "low", "--seed", "0",
             "--backend", "mock")
    row = json.loads(run(installed, "clt", "trial", *trial).stdout)
    assert row["task"] == "cake" and row["result"] in ("success", "failure")
    run(installed, "clt", "--log-level", "WARNING", "sweep", "--config", "paper_demo", "--set", "grid.tasks=[cake]",
        "--set", "grid.maps=[low]", "--set", "grid.construals=[none]", "--out", "results/one")
    report = run(installed, "clt", "--log-level", "WARNING", "report", "results/one")
    assert "1 trials, 1 condition(s)" in report.stdout
    assert (work / "results" / "one" / "report" / "report.md").is_file()
    with sqlite3.connect(work / "results" / "one" / "results.sqlite") as db:
        stored = [json.loads(r) for (r,) in db.execute("SELECT row FROM trials")]
    outcome = ("result", "plan_runs", "ticks", "distance_cm", "observations", "last_plan")
    assert [{k: r[k] for k in outcome} for r in stored] == [{k: row[k] for k in outcome}]


def test_installed_defaults_stay_out_of_the_package(installed):
    """A built-in condition's relative paths count from ./configs (its results go to ./results/demo,
    not into site-packages); caches go to the user's cache folder."""
    _bin, work, env = installed
    probe = ("import json; from harness.config import load_config; c = load_config('paper_demo')\n"
             "print(json.dumps([str(c.experiment.out), str(c.knowledge.cache), str(c.knowledge.vectors_cache)]))")
    out, cache, vectors = map(Path, json.loads(run(installed, "python", "-c", probe).stdout))
    assert out == work / "results" / "demo"
    assert cache.parent == vectors.parent == Path(env["XDG_CACHE_HOME"]) / "clt-harness"
