"""The command line, run as a user runs it: a subprocess of ``python -m harness``."""

from __future__ import annotations

import shutil
import subprocess
import sys

from harness import PROJECT_ROOT


def clt(*args, env_extra=None):
    import os

    env = dict(os.environ, **(env_extra or {}))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True,
                          cwd=PROJECT_ROOT, env=env, timeout=120)


def test_help_lists_commands():
    out = clt("--help")
    assert out.returncode == 0 and "data" in out.stdout


def test_data_check_passes_on_the_authors_files(clt_dir):
    out = clt("data", "check", str(clt_dir))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "items: 746 (413 DrawItem, 333 DrawBlock)" in out.stdout
    assert "locations: low 6, medium 12, high 18" in out.stdout
    assert "1369 free" in out.stdout
    assert "Malmo 0.37 would reject 1: end crystal" in out.stdout
    assert out.stdout.count(" ok\n") == 4


def test_data_check_fails_on_a_corrupted_copy(clt_copy):
    with open(clt_copy / "conceptnet.xlsx", "ab") as fh:
        fh.write(b"\0")
    out = clt("data", "check", str(clt_copy))
    assert out.returncode == 4
    assert "conceptnet.xlsx" in out.stdout and "MISMATCH" in out.stdout
    assert out.stderr.count("\n") == 1 and out.stderr.startswith(f"clt: error: data directory {clt_copy}: 1 problem")


def test_config_errors_are_one_line_and_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("grid:\n  maps: [huge]\n")
    out = clt("data", "check", "--config", str(bad))
    assert out.returncode == 2
    assert out.stderr.strip() == f"clt: error: {bad}: grid.maps[0]: 'huge' is not one of low, medium, high"


def test_walk_against_no_malmo_is_one_clear_line(tmp_path, clt_dir):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]          # nothing listens there once the block ends
    cfg = tmp_path / "malmo.yaml"
    cfg.write_text(f"data: {{clt_dir: {clt_dir}}}\n"
                   f"backend: {{kind: malmo, malmo: ['127.0.0.1:{port}'], connect_timeout_s: 1}}\n")
    out = clt("walk", "--config", str(cfg), "--map", "low", "--to", "house")
    assert out.returncode == 3
    waiting, error = out.stderr.strip().split("\n")      # says at once what it waits for, then why it gave up
    assert waiting.endswith(f"INFO harness.malmo.client: connecting to a MalmoEnv service at 127.0.0.1:{port} "
                            "(waiting up to 1 s)")
    assert error.startswith(
        f"clt: error: no Malmo at 127.0.0.1:{port} — start Minecraft with launchClient.sh -port {port} -env, "
        "or use --backend mock")


def test_walk_refuses_a_bad_start_naming_the_flag():
    out = clt("walk", "--config", "configs/demo.yaml", "--map", "low", "--to", "house", "--from", "1,north")
    assert out.returncode == 2
    assert out.stderr.strip() == "clt: error: --from: '1,north' should be X,Z (two numbers, e.g. 42.5,700)"
