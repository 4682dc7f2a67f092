"""Where the MalmoEnv services come from: running Malmo clients, or mock servers we start.

Both backends give a list of ``host:port`` addresses inside a ``with`` block. The mock backend
starts ``python -m mock_minecraft --port 0`` as a subprocess per address, reads the port it
announces (``listening on HOST:PORT``), waits until it answers, and stops it when the block ends.
No mock outlives the harness: each runs in a session of its own (a Ctrl-C at the terminal reaches
only the harness, which then stops it in order), is stopped when the interpreter exits (an
``atexit`` hook), and watches the process that started it (``--parent-pid``), so that even after a
``kill -9`` of the harness it stops by itself within a second.
"""

from __future__ import annotations

import atexit
import logging
import os
import re
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

from harness.config import BackendConfig
from harness.malmo.client import MalmoUnavailable

log = logging.getLogger(__name__)
_LISTENING = re.compile(r"listening on ([\w.\-]+|\[[0-9a-fA-F:]+\]):(\d+)")
_LIVE: set[subprocess.Popen] = set()


@dataclass(frozen=True)
class Address:
    host: str
    port: int

    def __str__(self) -> str:
        return f"{self.host}:{self.port}"


def parse_address(text: str) -> Address:
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"{text!r} is not host:port")
    return Address(host, int(port))


def wait_until_answering(address: Address, timeout: float = 10.0) -> None:
    """Block until a MalmoEnv service at ``address`` answers a ``<Status/>``."""
    from harness.malmo.protocol import Connection, ProtocolError

    deadline = time.monotonic() + timeout
    while True:
        try:
            conn = Connection(address.host, address.port, 2.0, 5.0)
            try:
                conn.status()
                return
            finally:
                conn.close()
        except ProtocolError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.1)


def mock_args(cfg: BackendConfig) -> list[str]:
    """The mock's options for ``backend.mock_clock`` and its companions, and ``backend.mock_spin_us``."""
    spin = ["--spin-us", str(cfg.mock_spin_us)]
    if cfg.mock_clock == "stepped":
        return spin
    return ["--clock", "free", "--start-delay", repr(cfg.mock_start_delay_s),
            "--tick-jitter", repr(cfg.mock_tick_jitter), *([] if cfg.mock_step_waits else ["--no-step-wait"]), *spin]


class MockServer:
    """One ``mock_minecraft`` process on 127.0.0.1."""

    def __init__(self, ticks_per_step: int = 1, lag_ticks: int = 0, startup_timeout: float = 30.0,
                 extra_args: Sequence[str] = ()):
        cmd = [sys.executable, "-m", "mock_minecraft", "--host", "127.0.0.1", "--port", "0",
               "--ticks-per-step", str(ticks_per_step), "--lag", str(lag_ticks), "--parent-pid", str(os.getpid()),
               *extra_args]
        self.process = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.PIPE, text=True, bufsize=1, start_new_session=True,
                                        env=dict(os.environ, PYTHONUNBUFFERED="1"))
        _LIVE.add(self.process)
        self.address = self._wait_for_address(startup_timeout)
        wait_until_answering(self.address, startup_timeout)
        log.info("mock_minecraft pid %d listening on %s", self.process.pid, self.address)

    def _wait_for_address(self, timeout: float) -> Address:
        found: list[Address] = []
        last: list[str] = []
        ready = threading.Event()
        stderr = self.process.stderr
        assert stderr is not None

        def pump() -> None:  # keep draining stderr so the mock never blocks on a full pipe
            for line in stderr:
                line = line.rstrip()
                last[:] = [line]
                m = _LISTENING.search(line)
                if m and not found:
                    found.append(Address(m.group(1).strip("[]"), int(m.group(2))))
                    ready.set()
                log.debug("mock[%d] %s", self.process.pid, line)
            ready.set()

        threading.Thread(target=pump, name=f"mock-{self.process.pid}-stderr", daemon=True).start()
        if not ready.wait(timeout) or not found:
            try:   # stderr ended without the port: the mock is exiting, and says why on its last line
                code = self.process.wait(5) if ready.is_set() else self.process.poll()
            except subprocess.TimeoutExpired:
                code = None
            self.stop()
            if code is not None:
                said = f": {last[0]}" if last else ""
                raise MalmoUnavailable(f"the mock server (python -m mock_minecraft) exited with code {code} "
                                       f"before serving{said}")
            raise MalmoUnavailable(f"the mock server (python -m mock_minecraft) did not announce its port "
                                   f"within {timeout:g} s")
        return found[0]

    def stop(self, timeout: float = 5.0) -> None:
        proc = self.process
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout)
        _LIVE.discard(proc)


def terminate_all() -> None:
    """SIGTERM to every mock server this process started, without waiting (each stops by itself):
    for a process that is about to end at once."""
    for proc in list(_LIVE):
        if proc.poll() is None:
            proc.terminate()


@atexit.register
def _stop_leftovers() -> None:
    for proc in list(_LIVE):
        if proc.poll() is None:
            proc.kill()
            proc.wait(5)


@contextmanager
def mock_servers(n: int, ticks_per_step: int = 1, lag_ticks: int = 0,
                 extra_args: Sequence[str] = ()) -> Iterator[list[Address]]:
    """Start ``n`` mock servers; stop them all when the block ends, whatever happens."""
    servers: list[MockServer] = []
    try:
        for _ in range(n):
            servers.append(MockServer(ticks_per_step, lag_ticks, extra_args=extra_args))
        yield [s.address for s in servers]
    finally:
        for s in servers:
            s.stop()


@contextmanager
def services(cfg: BackendConfig, n: int = 1) -> Iterator[list[Address]]:
    """The MalmoEnv addresses for ``n`` parallel workers under the configured backend."""
    if cfg.kind == "mock":
        with mock_servers(n, cfg.ticks_per_step, cfg.lag_ticks, mock_args(cfg)) as addresses:
            yield addresses
        return
    addresses = [parse_address(a) for a in cfg.malmo]
    if n > len(addresses):
        raise ValueError(f"{n} workers need {n} Malmo clients; backend.malmo lists {len(addresses)}")
    yield addresses[:n]
