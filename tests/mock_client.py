"""Test-side helpers: start the mock as a real process and talk MalmoEnv to it over TCP.

``MockProcess`` runs ``python -m mock_minecraft --port 0``, reads the port from its
"listening on" line and keeps its log; ``Client`` writes each request in one ``sendall``, as our
harness's client does.
"""

from __future__ import annotations

import json
import os
import re
import resource
import socket
import struct
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LISTENING = re.compile(r"listening on ([\d.]+):(\d+)")


class MockProcess:
    def __init__(self, *options: str, fd_limit: int | None = None):
        env = dict(os.environ, PYTHONUNBUFFERED="1")

        def limit_fds() -> None:              # runs in the child, before the mock starts
            resource.setrlimit(resource.RLIMIT_NOFILE, (fd_limit, fd_limit))

        self.proc = subprocess.Popen([sys.executable, "-m", "mock_minecraft", "--port", "0", *options],
                                     cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                     text=True, preexec_fn=limit_fds if fd_limit else None)
        self.lines: list[str] = []
        self._ready = threading.Event()
        self.port = 0
        threading.Thread(target=self._drain, daemon=True).start()
        if not self._ready.wait(30) or not self.port:
            self.stop()
            raise RuntimeError("mock did not start:\n" + "".join(self.lines))

    def _drain(self) -> None:
        for line in self.proc.stderr:
            self.lines.append(line)
            match = LISTENING.search(line)
            if match and not self.port:
                self.port = int(match.group(2))
                self._ready.set()
        self._ready.set()

    def log_text(self) -> str:
        return "".join(self.lines)

    def wait_for_log(self, pattern: str, timeout: float = 10.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for line in list(self.lines):
                if re.search(pattern, line):
                    return line
            time.sleep(0.02)
        raise AssertionError(f"no log line matching {pattern!r} in:\n{self.log_text()}")

    def wait_for_count(self, text: str, count: int, timeout: float = 10.0) -> None:
        """Wait until ``text`` has appeared ``count`` times in the log (it is read as it comes)."""
        deadline = time.monotonic() + timeout
        while self.log_text().count(text) < count and time.monotonic() < deadline:
            time.sleep(0.02)

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def framed(data: bytes | str) -> bytes:
    if isinstance(data, str):
        data = data.encode()
    return struct.pack("!I", len(data)) + data


@dataclass
class StepReply:
    frame: bytes
    reward: float
    done: int
    sent: int
    info: str | None
    turn_key: bytes | None

    @property
    def obs(self) -> dict:
        return json.loads(self.info)


class Client:
    def __init__(self, port: int, hello: bytes = b"<MalmoEnv0.37.0/>"):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=20)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        if hello:
            self.send(hello)

    def close(self) -> None:
        self.sock.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def send(self, *messages: bytes | str) -> None:
        self.sock.sendall(b"".join(framed(m) for m in messages))

    def _exact(self, n: int) -> bytes:
        buf = bytearray()
        while len(buf) < n:
            chunk = self.sock.recv(n - len(buf))
            if not chunk:
                raise ConnectionError("server closed the connection")
            buf += chunk
        return bytes(buf)

    def recv(self) -> bytes:
        (n,) = struct.unpack("!I", self._exact(4))
        return self._exact(n)

    def recv_int(self) -> int:
        data = self.recv()
        assert len(data) == 4, data
        return struct.unpack("!i", data)[0]

    def closed_by_server(self, timeout: float = 5.0) -> bool:
        """True if the server closes the connection (EOF) without sending anything."""
        self.sock.settimeout(timeout)
        try:
            return self.sock.recv(1) == b""
        except ConnectionResetError:
            return True
        except socket.timeout:
            return False

    def mission_init(self, xml: bytes, token: str) -> tuple[int, bytes]:
        self.send(xml, token)
        return self.recv_int(), self.recv()

    def start(self, xml: bytes, token: str = "test-exp:0:1:1") -> None:
        started, key = self.mission_init(xml, token)
        assert (started, key) == (1, b""), (started, key)

    def step(self, actions: str = "", option: int = 0, turn_key: bytes = b"") -> StepReply:
        message = f"<Step{option}>{actions}</Step{option} >"
        if option < 2:
            self.send(message, turn_key)
        else:
            self.send(message)
        frame = self.recv()
        reward, done, sent = struct.unpack("!dbb", self.recv())
        info = self.recv().decode() if option in (0, 2) else None
        key = self.recv() if option < 2 else None
        return StepReply(frame, reward, done, sent, info, key)

    def peek(self) -> tuple[bytes, int]:
        self.send("<Peek/>")
        frame = self.recv()
        done = self.recv()
        assert len(done) == 1
        return frame, done[0]

    def quit(self) -> int:
        self.send("<Quit/>")
        return self.recv_int()


def start_mock(*options: str):
    """Generator for a pytest fixture: a mock process that is stopped (and reaped) afterwards."""
    process = MockProcess(*options)
    try:
        yield process
    finally:
        assert process.stop() is not None
