"""``clt mock`` runs the same program as ``python -m mock_minecraft``."""

from __future__ import annotations

import re
import signal
import subprocess
import sys

from harness.cli import build_parser
from harness.commands.mock import command_line
from mock_client import ROOT, Client


def test_clt_mock_passes_its_options_through():
    args = build_parser().parse_args(["--log-level", "WARNING", "mock", "--port", "0", "--lag", "2", "--realtime",
                                      "--spin-us", "0", "--hello-timeout", "5", "--strict"])
    argv = command_line(args)
    assert "--strict" in argv and argv[argv.index("--error-prefix") + 1] == "clt"
    assert argv[1:3] == ["-m", "mock_minecraft"]
    assert argv[argv.index("--lag") + 1] == "2" and "--realtime" in argv
    assert argv[argv.index("--spin-us") + 1] == "0"
    assert argv[argv.index("--hello-timeout") + 1] == "5.0"
    assert argv[argv.index("--log-level") + 1] == "WARNING"


def test_clt_mock_passes_its_clock_options_through():
    args = build_parser().parse_args(["mock", "--port", "0", "--clock", "free", "--start-delay", "2.5",
                                      "--tick-jitter", "0.25"])
    argv = command_line(args)
    assert argv[argv.index("--clock") + 1] == "free"
    assert argv[argv.index("--start-delay") + 1] == "2.5"
    assert argv[argv.index("--tick-jitter") + 1] == "0.25"


def test_clt_mock_serves_and_stops_on_sigint():
    proc = subprocess.Popen([sys.executable, "-m", "harness", "mock", "--port", "0"], cwd=ROOT,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stderr.readline()
        port = int(re.search(r"listening on 127\.0\.0\.1:(\d+)", line).group(1))
        with Client(port) as c:
            c.send("<Status/>")
            assert c.recv() == b"{}"
        proc.send_signal(signal.SIGINT)
        assert proc.wait(10) == 0
        assert "SIGINT received: shutting down" in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_a_mock_that_cannot_start_is_reported_with_its_own_reason(tmp_path, monkeypatch):
    import pytest

    from harness.malmo.backends import MockServer
    from harness.malmo.client import MalmoUnavailable

    monkeypatch.setenv("MALMO_XSD_PATH", str(tmp_path))
    with pytest.raises(MalmoUnavailable, match=r"exited with code 2 before serving: mock_minecraft: error: "
                                               rf"MALMO_XSD_PATH='{tmp_path}': no MissionInit\.xsd there"):
        MockServer()
