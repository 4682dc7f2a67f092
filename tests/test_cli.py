"""The command line, run as a user runs it: a subprocess of ``python -m harness``."""

from __future__ import annotations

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
    assert "the harness leaves these out of every mission (never drawn)" in out.stdout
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
    assert out.stderr.strip() == f"clt: error: {bad}: grid.maps[0]: 'huge' is not a registered map complexity " \
                                 "(registered: low, medium, high; a plugin module listed under plugins: registers more)"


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


def _raw_peer(answer: bytes):
    """A TCP server on 127.0.0.1 that answers every connection's first bytes with ``answer``."""
    import socket
    import threading

    server = socket.create_server(("127.0.0.1", 0))

    def serve():
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            with conn:
                conn.recv(65536)
                conn.sendall(answer)
                conn.recv(65536)

    threading.Thread(target=serve, daemon=True).start()
    return server


def test_walk_against_a_peer_that_is_not_malmo_env_says_so(tmp_path, clt_dir):
    from loopback import Loopback

    cfg = tmp_path / "malmo.yaml"
    with Loopback({}) as http:
        port = int(http.url.rsplit(":", 1)[1])
        cfg.write_text(f"data: {{clt_dir: {clt_dir}}}\n"
                       f"backend: {{kind: malmo, malmo: ['127.0.0.1:{port}'], connect_timeout_s: 2}}\n")
        out = clt("walk", "--config", str(cfg), "--map", "low", "--to", "house", "--log-level", "WARNING")
    assert out.returncode == 3
    assert out.stderr.startswith(f"clt: error: 127.0.0.1:{port} is not a MalmoEnv service: it answered '<!DOCTYPE HTML")
    assert out.stderr.count("\n") == 1
    huge = _raw_peer(b"\x7f\xff\xff\xffHTTP/1.1 400 Bad Request\r\n\r\n")
    try:
        port = huge.getsockname()[1]
        cfg.write_text(f"data: {{clt_dir: {clt_dir}}}\n"
                       f"backend: {{kind: malmo, malmo: ['127.0.0.1:{port}'], connect_timeout_s: 2}}\n")
        out = clt("--log-level", "WARNING", "walk", "--config", str(cfg), "--map", "low", "--to", "house")
    finally:
        huge.close()
    assert out.returncode == 3 and out.stderr.count("\n") == 1
    assert f"127.0.0.1:{port} is not a MalmoEnv service: it answered '....HTTP/1.1 400 Bad Request....' " \
           f"(a length prefix of {0x7fffffff} bytes)" in out.stderr


def test_log_level_before_or_after_the_command_and_tracebacks_only_with_debug(tmp_path):
    quiet = clt("data", "check", str(tmp_path / "absent"))
    assert quiet.returncode == 4 and "Traceback" not in quiet.stderr and quiet.stderr.count("\n") == 1
    for argv in (("--log-level", "DEBUG", "data", "check", str(tmp_path / "absent")),
                 ("data", "check", str(tmp_path / "absent"), "--log-level", "debug")):
        loud = clt(*argv)
        assert loud.returncode == 4 and "Traceback (most recent call last)" in loud.stderr
        assert loud.stderr.splitlines()[-1] == quiet.stderr.strip()


def test_an_unexpected_failure_is_an_internal_error_line(capsys):
    import argparse

    from harness.commands.errors import EXIT_INTERNAL, OneLineParser, add_log_level, run_main

    def broken(args):
        return {}["no such key"]

    parser = OneLineParser(prog="x")
    add_log_level(parser)
    assert run_main("x", parser, [], broken) == EXIT_INTERNAL
    err = capsys.readouterr().err
    assert err == ("x: error: internal error: KeyError: 'no such key'; rerun with --log-level DEBUG for the "
                   "traceback\n")
    assert run_main("x", parser, ["--log-level", "DEBUG"], broken) == EXIT_INTERNAL
    err = capsys.readouterr().err
    assert "Traceback" in err and err.splitlines()[-1] == "x: error: internal error: KeyError: 'no such key'"
    assert isinstance(parser, argparse.ArgumentParser)


def test_help_documents_the_exit_codes():
    out = clt("--help")
    assert out.returncode == 0
    for line in ("2    usage or configuration", "3    no game or no connection", "4    data",
                 "1    internal error"):
        assert line in out.stdout
    readme = (PROJECT_ROOT / "README.md").read_text(encoding="utf-8")
    from harness.commands.errors import EXIT_CODES_HELP

    assert EXIT_CODES_HELP.split("\n", 1)[1].split("\nerrors are")[0] in readme


def test_the_mock_uses_the_same_exit_codes():
    import mock_minecraft.__main__ as mock_main
    from harness.commands import errors

    assert (mock_main.EXIT_INTERNAL, mock_main.EXIT_USAGE, mock_main.EXIT_NO_GAME) == \
        (errors.EXIT_INTERNAL, errors.EXIT_USAGE, errors.EXIT_NO_GAME)


def test_every_known_error_type_exists():
    from harness.commands.errors import _KNOWN, known_type

    for name in _KNOWN:
        assert isinstance(known_type(name), type), name


def test_mission_census_prints_each_location_and_what_was_left_out():
    out = clt("--log-level", "ERROR", "mission", "--config", "configs/paper.yaml", "--map", "low", "--task", "cake",
              "--seed", "0", "--census")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("census of the low map, seed 0 (placement authors_exact, terrain authors")
    assert lines[1].split()[:6] == ["location", "items", "seen", "moved", "hidden", "removed"]
    assert [line.split()[0] for line in lines[3:9]] == ["landfill", "lake", "restaurant", "brewery", "house", "church"]
    total = lines[-2].split()
    assert total[0] == "all" and int(total[1]) == sum(int(line.split()[1]) for line in lines[3:9])
    assert lines[-1].startswith("not drawn: their item end_crystal (end crystal")
