"""Every command, every bad input: one line on stderr, the documented exit code, no traceback.

Each row of :data:`BAD_INPUTS` runs one command as a user runs it (a subprocess) and checks that
it exits with the row's code, writes exactly one line to stderr, ``PROG: error: ...``, with no
traceback, and that the line names the row's values. To cover a new command, add rows: the
``argv`` and ``env`` values may use the placeholders of :func:`placeholders`.
"""

from __future__ import annotations

import os
import shutil
import socket
import sqlite3
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from harness import PROJECT_ROOT
from harness.commands.errors import EXIT_DATA, EXIT_NO_GAME, EXIT_USAGE
from harness.experiment.store import ResultStore
from harness.malmo.record import Recorder
from clt_world.malmo_types import schema_dir
from results_store import trial_row

CLT = (sys.executable, "-m", "harness")
MOCK = (sys.executable, "-m", "mock_minecraft")
MAP_MODULE = (sys.executable, "-m", "harness.commands.map")
DISTANCES = (sys.executable, "benchmarks/paper_distances.py")
DEMO = "configs/demo.yaml"
WALK = ("walk", "--config", DEMO, "--map", "low", "--to", "house")
MISSION = ("mission", "--map", "low", "--task", "cake", "--seed", "1")
TRIAL = ("trial", "--config", DEMO, "--task", "cake", "--construal", "none", "--map", "low", "--seed", "0")


@dataclass(frozen=True)
class Bad:
    """One bad input: the command line, extra environment, the exit code, what the line must name."""
    argv: tuple[str, ...]
    code: int
    names: tuple[str, ...]
    env: dict[str, str] = field(default_factory=dict)
    program: tuple[str, ...] = CLT

    @property
    def prefix(self) -> str:
        return {CLT: "clt", MOCK: "mock_minecraft", MAP_MODULE: "mission_map", DISTANCES: "paper_distances"}[self.program]


BAD_INPUTS: dict[str, Bad] = {
    # clt itself
    "unknown command": Bad(("sweeep",), EXIT_USAGE, ("'sweeep'",)),
    "bad log level": Bad(("--log-level", "LOUD", "data", "check"), EXIT_USAGE, ("--log-level", "'LOUD'")),
    "bad log level after the command": Bad(("data", "check", "--log-level", "LOUD"), EXIT_USAGE, ("'LOUD'",)),
    # clt data
    "data check: no such directory": Bad(("data", "check", "{tmp}/absent"), EXIT_DATA, ("{tmp}/absent",)),
    "data check: duplicate key": Bad(("data", "check", "--config", "{dup_yaml}"), EXIT_USAGE,
                                     ("{dup_yaml}", "line 4", "duplicate key 'trial'")),
    "data check: missing config": Bad(("data", "check", "--config", "{tmp}/absent.yaml"), EXIT_USAGE,
                                      ("{tmp}/absent.yaml",)),
    "data check: not text": Bad(("data", "check", "--config", "{binary}"), EXIT_USAGE, ("{binary}", "UTF-8")),
    "data check: not YAML": Bad(("data", "check", "--config", "{not_xml}"), EXIT_USAGE, ("{not_xml}",)),
    "data check: damaged data": Bad(("data", "check", "{damaged_data}"), EXIT_DATA, ("truth.xlsx", "MISMATCH")),
    "data fetch: unknown file": Bad(("data", "fetch", "lexvec"), EXIT_USAGE, ("'lexvec'",)),
    "data fetch: offline": Bad(("data", "fetch", "numberbatch", "--url", "http://127.0.0.1:{closed_port}/nb.txt.gz",
                                "--dest", "{tmp}/nb.txt.gz"), EXIT_NO_GAME,
                               ("127.0.0.1:{closed_port}", "check the network")),
    "data fetch: not an http URL": Bad(("data", "fetch", "numberbatch", "--url", "ftp://example.org/nb.txt.gz"),
                                       EXIT_USAGE, ("--url", "'ftp://example.org/nb.txt.gz'")),
    "data fetch: unwritable destination": Bad(("data", "fetch", "numberbatch", "--dest", "/proc/no-such/nb.txt.gz"),
                                              EXIT_USAGE, ("--dest", "/proc/no-such/nb.txt.gz")),
    # clt mission
    "mission: unknown task": Bad(("mission", "--map", "low", "--task", "caek", "--seed", "1"), EXIT_USAGE,
                                 ("--task", "'caek'", "'cake'")),
    "mission: task in capitals": Bad(("mission", "--map", "low", "--task", "Cake", "--seed", "1"), EXIT_USAGE,
                                     ("--task", "'Cake'", "did you mean 'cake'")),
    "mission: a value shown as typed": Bad(("mission", "--map", "low", "--task", "dark  oak boat", "--seed", "1"),
                                           EXIT_USAGE, ("--task", "'dark  oak boat'", "did you mean 'dark oak boat'")),
    "mission: bad map": Bad(("mission", "--map", "huge", "--task", "cake", "--seed", "1"), EXIT_USAGE, ("'huge'",)),
    "mission: bad seed": Bad(("mission", "--map", "low", "--task", "cake", "--seed", "x"), EXIT_USAGE,
                             ("--seed", "'x'")),
    "mission: start outside the town": Bad((*MISSION, "--at", "9999,9999"), EXIT_USAGE,
                                           ("--at", "'9999,9999'", "outside the town")),
    "mission: unwritable output": Bad((*MISSION, "-o", "{tmp}/no/dir/m.xml"), EXIT_USAGE, ("-o", "{tmp}/no/dir/m.xml")),
    "mission: validate a non-mission": Bad(("mission", "--validate", "{not_mission}"), EXIT_DATA,
                                           ("{not_mission}", "root element")),
    "mission: validate a missing file": Bad(("mission", "--validate", "{tmp}/absent.xml"), EXIT_USAGE,
                                            ("--validate", "{tmp}/absent.xml")),
    "mission: MALMO_XSD_PATH wrong": Bad(MISSION, EXIT_USAGE, ("MALMO_XSD_PATH", "{tmp}/no-schemas"),
                                         env={"MALMO_XSD_PATH": "{tmp}/no-schemas"}),
    "mission: a broken schema": Bad(MISSION, EXIT_DATA, ("{broken_schemas}/Mission.xsd", "not a readable Malmo schema"),
                                    env={"MALMO_XSD_PATH": "{broken_schemas}"}),
    "mission: CLT_DATA wrong": Bad(MISSION, EXIT_DATA, ("{tmp}/no-data",), env={"CLT_DATA": "{tmp}/no-data"}),
    # clt map (and the module it replaces)
    "map: a non-mission": Bad(("map", "--xml", "{not_mission}"), EXIT_DATA, ("--xml", "{not_mission}", "root element")),
    "map: not XML": Bad(("map", "--xml", "{not_xml}"), EXIT_DATA, ("--xml", "{not_xml}", "not well-formed")),
    "map: missing file": Bad(("map", "--xml", "{tmp}/absent.xml"), EXIT_USAGE, ("--xml", "{tmp}/absent.xml")),
    "map: bad config": Bad(("map", "--config", "{dup_yaml}"), EXIT_USAGE, ("{dup_yaml}", "duplicate key")),
    "map: missing data": Bad(("map",), EXIT_DATA, ("{tmp}/no-data",), env={"CLT_DATA": "{tmp}/no-data"}),
    "map: missing schemas": Bad(("map", "-o", "{tmp}/m.png"), EXIT_USAGE, ("MALMO_XSD_PATH", "{tmp}/no-schemas"),
                                env={"MALMO_XSD_PATH": "{tmp}/no-schemas"}),
    "map: unwritable output": Bad(("map", "-o", "/proc/no-such/m.png"), EXIT_USAGE, ("-o", "/proc/no-such/m.png")),
    "map: bad seed": Bad(("map", "--seed", "x"), EXIT_USAGE, ("--seed", "'x'")),
    "mission_map module: a non-mission": Bad(("--xml", "{not_mission}"), EXIT_DATA, ("{not_mission}",),
                                             program=MAP_MODULE),
    "mission_map module: bad config": Bad(("--config", "{tmp}/absent.yaml"), EXIT_USAGE, ("{tmp}/absent.yaml",),
                                          program=MAP_MODULE),
    # clt mock (and python -m mock_minecraft)
    "mock: port out of range": Bad(("mock", "--port", "99999"), EXIT_USAGE, ("--port", "99999")),
    "mock: negative lag": Bad(("mock", "--port", "0", "--lag", "-1"), EXIT_USAGE, ("--lag", "-1")),
    "mock: negative spin": Bad(("mock", "--port", "0", "--spin-us", "-5"), EXIT_USAGE, ("--spin-us", "-5")),
    "mock: zero ticks per step": Bad(("mock", "--port", "0", "--ticks-per-step", "0"), EXIT_USAGE,
                                     ("--ticks-per-step", "0")),
    "mock: bad hello timeout": Bad(("mock", "--port", "0", "--hello-timeout", "-1"), EXIT_USAGE,
                                   ("--hello-timeout", "'-1'")),
    "mock: port in use": Bad(("mock", "--port", "{busy_port}"), EXIT_NO_GAME, ("--port {busy_port}", "cannot listen")),
    "mock: MALMO_XSD_PATH wrong": Bad(("mock", "--port", "0"), EXIT_USAGE, ("MALMO_XSD_PATH", "{tmp}/no-schemas"),
                                      env={"MALMO_XSD_PATH": "{tmp}/no-schemas"}),
    "mock: unknown clock": Bad(("mock", "--port", "0", "--clock", "fast"), EXIT_USAGE, ("--clock", "'fast'")),
    "mock: tick jitter of 1": Bad(("mock", "--port", "0", "--tick-jitter", "1"), EXIT_USAGE, ("--tick-jitter", "'1'")),
    "mock: negative start delay": Bad(("mock", "--port", "0", "--start-delay", "-2"), EXIT_USAGE,
                                      ("--start-delay", "'-2'")),
    "mock module: negative lag": Bad(("--port", "0", "--lag", "-1"), EXIT_USAGE, ("--lag", "-1"), program=MOCK),
    "mock module: no port": Bad((), EXIT_USAGE, ("--port",), program=MOCK),
    "mock module: port in use": Bad(("--port", "{busy_port}"), EXIT_NO_GAME, ("{busy_port}",), program=MOCK),
    # clt walk
    "walk: location not on the map": Bad(("walk", "--config", DEMO, "--map", "low", "--to", "farm"), EXIT_USAGE,
                                         ("--to", "'farm'", "not on the low map", "medium and high")),
    "walk: location in capitals": Bad(("walk", "--config", DEMO, "--map", "high", "--to", "Gas Station"), EXIT_USAGE,
                                      ("--to", "'Gas Station'", "did you mean 'gas station'")),
    "walk: unknown location": Bad(("walk", "--config", DEMO, "--map", "low", "--to", "moon"), EXIT_USAGE,
                                  ("--to", "'moon'", "landfill")),
    "walk: start outside the town": Bad((*WALK, "--from", "9999,9999"), EXIT_USAGE, ("--from", "'9999,9999'")),
    "walk: start not a point": Bad((*WALK, "--from", "1,north"), EXIT_USAGE, ("--from", "'1,north'")),
    "walk: every zero": Bad((*WALK, "--every", "0"), EXIT_USAGE, ("--every", "0")),
    "walk: no config": Bad(("walk", "--map", "low", "--to", "house"), EXIT_USAGE, ("--config",)),
    "walk: duplicate key": Bad(("walk", "--config", "{dup_yaml}", "--map", "low", "--to", "house"), EXIT_USAGE,
                               ("{dup_yaml}", "duplicate key 'trial'")),
    "walk: unwritable picture": Bad((*WALK, "--png", "/proc/no-such/walk.png"), EXIT_USAGE,
                                    ("--png", "/proc/no-such/walk.png")),
    "walk: port out of range in the config": Bad(("walk", "--config", "{bad_port_yaml}", "--map", "low", "--to", "house"),
                                                 EXIT_USAGE, ("{bad_port_yaml}", "backend.malmo[0]", "99999")),
    "walk: MALMO_XSD_PATH wrong": Bad(WALK, EXIT_USAGE, ("MALMO_XSD_PATH", "{tmp}/no-schemas"),
                                      env={"MALMO_XSD_PATH": "{tmp}/no-schemas"}),
    "walk: CLT_DATA wrong": Bad(WALK, EXIT_DATA, ("{tmp}/no-data",), env={"CLT_DATA": "{tmp}/no-data"}),
    # clt trial
    "trial: unknown task": Bad((*TRIAL[:4], "caek", *TRIAL[5:]), EXIT_USAGE, ("--task", "'caek'", "'cake'")),
    "trial: task in capitals": Bad((*TRIAL[:4], "Cake", *TRIAL[5:]), EXIT_USAGE, ("--task", "did you mean 'cake'")),
    "trial: unknown construal": Bad((*TRIAL[:6], "guess", *TRIAL[7:]), EXIT_USAGE, ("--construal", "'guess'")),
    "trial: bad seed": Bad((*TRIAL[:-1], "x"), EXIT_USAGE, ("--seed", "'x'")),
    "trial: unknown mock clock": Bad((*TRIAL, "--set", "backend.mock_clock=fast"), EXIT_USAGE,
                                     ("backend.mock_clock", "'fast'", "stepped, free")),
    "trial: bad --set": Bad((*TRIAL, "--set", "trial.max_plan=3"), EXIT_USAGE,
                            ("--set trial.max_plan=3", "did you mean 'max_plans'")),
    "trial: unwritable picture": Bad((*TRIAL, "--png", "/proc/no-such/t.png"), EXIT_USAGE,
                                     ("--png", "/proc/no-such/t.png")),
    "trial: picture under a file": Bad((*TRIAL, "--png", "{a_file}/t.png"), EXIT_USAGE,
                                       ("--png", "{a_file}", "is a file, not a directory")),
    "trial: connection refused, default time-out": Bad((*TRIAL, "--backend", "malmo", "--set",
                                                        "backend.malmo=['127.0.0.1:{closed_port}']", "--log-level",
                                                        "WARNING"), EXIT_NO_GAME,
                                                       ("no Malmo at 127.0.0.1:{closed_port}", "refused")),
    "trial: no Malmo": Bad((*TRIAL, "--backend", "malmo", "--set", "backend.malmo=['127.0.0.1:{closed_port}']",
                            "--set", "backend.connect_timeout_s=1", "--log-level", "WARNING"), EXIT_NO_GAME,
                           ("127.0.0.1:{closed_port}",)),
    # clt sweep
    "sweep: missing config": Bad(("sweep", "--config", "{tmp}/absent.yaml"), EXIT_USAGE, ("{tmp}/absent.yaml",)),
    "sweep: zero workers": Bad(("sweep", "--config", DEMO, "--workers", "0"), EXIT_USAGE, ("--workers", "0")),
    "sweep: more workers than Malmo clients": Bad(("sweep", "--config", DEMO, "--backend", "malmo", "--workers", "2",
                                                   "--out", "{tmp}/sweep"), EXIT_USAGE,
                                                  ("--workers", "2", "backend.malmo lists 1")),
    "sweep: unwritable results": Bad(("sweep", "--config", DEMO, "--out", "/proc/no-such/out"), EXIT_USAGE,
                                     ("--out", "/proc/no-such/out")),
    "sweep: not a results store": Bad(("sweep", "--config", DEMO, "--out", "{not_store}"), EXIT_DATA,
                                      ("{not_store}/results.sqlite", "not a results store")),
    "sweep: no Malmo": Bad(("sweep", "--config", DEMO, "--backend", "malmo", "--workers", "1",
                            "--out", "{tmp}/sweep-no-malmo",
                            "--set", "backend.malmo=['127.0.0.1:{closed_port}']", "--set", "backend.connect_timeout_s=1",
                            "--no-progress", "--log-level", "ERROR"), EXIT_NO_GAME,
                           ("every worker was taken out",)),
    "sweep: bad --set": Bad(("sweep", "--config", DEMO, "--set", "grid.maps=[huge]"), EXIT_USAGE,
                            ("--set grid.maps=[huge]", "'huge'")),
    "sweep: a seed beyond the store's integers": Bad(("sweep", "--config", DEMO, "--set",
                                                      "grid.seeds=[9223372036854775808]"), EXIT_USAGE,
                                                     ("grid.seeds[0]", "9223372036854775808", "9223372036854775807")),
    "sweep: a seed listed twice": Bad(("sweep", "--config", DEMO, "--set", "grid.seeds=[0, 0]"), EXIT_USAGE,
                                      ("--set grid.seeds=[0, 0]", "grid.seeds[1]", "listed twice")),
    "sweep: a map listed twice in the file": Bad(("sweep", "--config", "{dup_grid_yaml}"), EXIT_USAGE,
                                                 ("{dup_grid_yaml}", "grid.maps[2]",
                                                  "'low' is listed twice (first as grid.maps[0])")),
    "sweep: --out is a file": Bad(("sweep", "--config", DEMO, "--out", "{a_file}"), EXIT_USAGE,
                                  ("--out", "{a_file}", "is a file, not a directory")),
    "sweep: an empty store": Bad(("sweep", "--config", DEMO, "--out", "{empty_store}"), EXIT_DATA,
                                 ("{empty_store}/results.sqlite", "empty (0 bytes)")),
    "sweep: another program's SQLite file": Bad(("sweep", "--config", DEMO, "--out", "{foreign_store}"),
                                                EXIT_DATA, ("{foreign_store}/results.sqlite",
                                                            "not a results store of this harness", "tables notes")),
    "sweep: a damaged store": Bad(("sweep", "--config", DEMO, "--out", "{damaged_store}"), EXIT_DATA,
                                  ("{damaged_store}/results.sqlite",)),
    "sweep: connection refused, default time-out": Bad(("sweep", "--config", DEMO, "--backend", "malmo",
                                                        "--workers", "1", "--out", "{tmp}/sweep-refused", "--set",
                                                        "backend.malmo=['127.0.0.1:{closed_port}']", "--no-progress",
                                                        "--log-level", "ERROR"), EXIT_NO_GAME,
                                                       ("every worker was taken out",)),
    # clt report
    "report: no store": Bad(("report", "{tmp}"), EXIT_USAGE, ("{tmp}",)),
    "report: not a store": Bad(("report", "{not_store}"), EXIT_DATA, ("{not_store}",)),
    "report: a damaged store": Bad(("report", "{damaged_store}", "--out", "{tmp}/damaged-report"), EXIT_DATA,
                                   ("{damaged_store}/results.sqlite",)),
    "report: --out is a file": Bad(("report", "{good_store}", "--out", "{a_file}"), EXIT_USAGE,
                                   ("--out", "{a_file}", "is a file, not a directory")),
    "report: --out under a file": Bad(("report", "{good_store}", "--out", "{a_file}/report"), EXIT_USAGE,
                                      ("--out", "{a_file}", "is a file, not a directory")),
    # clt show and clt replay
    "show: no such record": Bad(("show", "{tmp}/absent.jsonl.gz"), EXIT_USAGE, ("RECORD", "{tmp}/absent.jsonl.gz")),
    "show: not a record": Bad(("show", "{not_xml}"), EXIT_DATA, ("{not_xml}", "line 1", "not a gzip file")),
    "show: a cut record": Bad(("show", "{cut_record}"), EXIT_DATA, ("{cut_record}", "line ", "--partial")),
    "show: no such run": Bad(("show", "{record}", "--run", "2"), EXIT_USAGE, ("--run", "2", "it has 1")),
    "show: unwritable picture": Bad(("show", "{record}", "--png", "/proc/no-such/t.png"), EXIT_USAGE,
                                    ("--png", "/proc/no-such/t.png")),
    "replay: a cut record": Bad(("replay", "{cut_record}"), EXIT_DATA, ("{cut_record}", "line ", "--partial")),
    "replay: negative tolerance": Bad(("replay", "{record}", "--tolerance", "-1"), EXIT_USAGE, ("--tolerance", "-1")),
    "replay: bad Malmo address": Bad(("replay", "{record}", "--backend", "malmo", "--malmo", "nowhere"), EXIT_USAGE,
                                     ("--malmo", "'nowhere'")),
    "replay: negative lag": Bad(("replay", "{record}", "--lag", "-2"), EXIT_USAGE, ("--lag", "-2")),
    # scripts
    "paper_distances: missing vectors": Bad(("--numberbatch", "{tmp}/absent.txt.gz"), EXIT_DATA,
                                            ("{tmp}/absent.txt.gz",), program=DISTANCES),
    "paper_distances: not vectors": Bad(("--numberbatch", "{not_xml}"), EXIT_DATA, ("{not_xml}", "word2vec"),
                                        program=DISTANCES),
}


@pytest.fixture(scope="module")
def placeholders(tmp_path_factory, clt_dir):
    """Values for the rows' ``{name}`` placeholders: files and ports in a bad state."""
    tmp = tmp_path_factory.mktemp("bad-inputs")
    (tmp / "dup.yaml").write_text("trial:\n  max_plans: 3\nname: twice\ntrial:\n  max_plans: 5\n")
    (tmp / "not-mission.xml").write_text('<?xml version="1.0"?>\n<svg xmlns="http://www.w3.org/2000/svg"/>\n')
    (tmp / "not-xml.txt").write_text("{ this: is not [ XML\n")
    (tmp / "binary.yaml").write_bytes(b"\xff\xfe\x00\x01 not text")
    (tmp / "bad-port.yaml").write_text("backend: {kind: malmo, malmo: ['127.0.0.1:99999']}\n")
    (tmp / "not-a-store").mkdir()
    (tmp / "not-a-store" / "results.sqlite").write_bytes(b"this is not SQLite, not at all " * 40)
    broken = tmp / "broken-schemas"
    shutil.copytree(schema_dir(), broken)
    (broken / "Mission.xsd").write_text("<xs:schema\n")
    damaged = tmp / "damaged-data"
    damaged.mkdir()
    for f in clt_dir.iterdir():
        (damaged / f.name).write_bytes(f.read_bytes() + (b"\0" if f.name == "truth.xlsx" else b""))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        closed = s.getsockname()[1]          # nothing listens there once the block ends
    record = tmp / "record.jsonl.gz"
    with Recorder(record, trial="bad-inputs") as rec:      # a record of one annotated run, without a game
        rec.note("plan_run_start", map="low", visits=[], start=[0, 0], route_mode="listed", motion="teleport")
        rec.note("plan_run_end", success=False, route=[], searches=[])
    (tmp / "cut.jsonl.gz").write_bytes(record.read_bytes()[:-12])
    busy = socket.create_server(("127.0.0.1", 0))
    stores = results_stores(tmp)
    yield {**stores,"tmp": str(tmp), "dup_yaml": str(tmp / "dup.yaml"), "not_mission": str(tmp / "not-mission.xml"),
           "not_xml": str(tmp / "not-xml.txt"), "damaged_data": str(damaged), "closed_port": str(closed),
           "busy_port": str(busy.getsockname()[1]),
           "bad_port_yaml": str(tmp / "bad-port.yaml"), "broken_schemas": str(broken),
           "binary": str(tmp / "binary.yaml"), "not_store": str(tmp / "not-a-store"),
           "record": str(record), "cut_record": str(tmp / "cut.jsonl.gz")}
    busy.close()


def results_stores(tmp: Path) -> dict[str, str]:
    """Results directories in a bad state (and a good one), and a regular file where a directory
    belongs."""
    (tmp / "a-file").write_text("a regular file\n")
    (tmp / "dup-grid.yaml").write_text(f"extends: {PROJECT_ROOT / DEMO}\ngrid: {{maps: [low, medium, low]}}\n")
    (tmp / "empty-store").mkdir()
    (tmp / "empty-store" / "results.sqlite").write_bytes(b"")
    (tmp / "foreign-store").mkdir()
    con = sqlite3.connect(tmp / "foreign-store" / "results.sqlite")
    con.execute("CREATE TABLE notes (text TEXT)")
    con.commit()
    con.close()
    rows = [trial_row("cake", c, "low", seed, True) for c in ("none", "direct") for seed in range(20)]
    for name in ("good-store", "damaged-store"):
        with ResultStore(tmp / name) as store:
            for row in rows:
                store.put_row(row, 1)
    damaged = tmp / "damaged-store" / "results.sqlite"
    with open(damaged, "r+b") as fh:          # garbage over its second and third pages
        fh.seek(4096)
        fh.write(b"\x5a" * 8192)
    return {"a_file": str(tmp / "a-file"), "dup_grid_yaml": str(tmp / "dup-grid.yaml"),
            "empty_store": str(tmp / "empty-store"), "foreign_store": str(tmp / "foreign-store"),
            "good_store": str(tmp / "good-store"), "damaged_store": str(tmp / "damaged-store")}


@pytest.mark.parametrize("case", list(BAD_INPUTS))
def test_a_bad_input_is_one_line_with_its_exit_code(case, placeholders):
    row = BAD_INPUTS[case]
    argv = [a.format(**placeholders) for a in row.argv]
    env = dict(os.environ, **{k: v.format(**placeholders) for k, v in row.env.items()})
    done = subprocess.run([*row.program, *argv], capture_output=True, text=True, cwd=PROJECT_ROOT, env=env,
                          timeout=120, stdin=subprocess.DEVNULL)
    err = done.stderr
    assert "Traceback" not in err, err
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert err.startswith(f"{row.prefix}: error: "), err
    for name in row.names:
        assert name.format(**placeholders) in err, err
    assert done.returncode == row.code, err


def test_every_clt_command_has_rows():
    from harness.cli import COMMANDS

    covered = {row.argv[0] for row in BAD_INPUTS.values() if row.program == CLT}
    assert set(COMMANDS) <= covered
