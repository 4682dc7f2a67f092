"""A bounded fuzz run: random and truncated frames at the mock, then a normal mission still runs."""

from __future__ import annotations

import random
import socket
import struct
import time

import pytest

from mock_client import Client, framed, start_mock
from mock_missions import MissionParts, mission_init, representative_mission

HELLO = framed("<MalmoEnv0.37.0/>")
SECONDS = 3.0


@pytest.fixture()
def mock():
    yield from start_mock()


def garbage(rng: random.Random, xml: bytes) -> bytes:
    """One connection's worth of bad or truncated traffic."""
    noise = rng.randbytes(rng.randint(0, 300))
    valid = [framed("<Step0>move 1</Step0 >") + framed(""), framed("<Peek/>"), framed("<Status/>"),
             framed(xml) + framed("fuzz:0:1:1"), framed("<Quit/>"), framed("<Echo>x</Echo>")]
    choice = rng.randrange(7)
    if choice == 0:
        return noise                                                  # no framing at all
    if choice == 1:
        return struct.pack("!I", rng.getrandbits(32)) + noise         # random length
    if choice == 2:
        return HELLO + noise                                          # hello, then garbage
    if choice == 3:
        return HELLO + framed(noise)                                  # a framed non-command
    stream = HELLO + b"".join(rng.choice(valid) for _ in range(rng.randint(1, 6)))
    if choice == 4:
        return stream[:rng.randint(0, len(stream))]                   # cut anywhere
    if choice == 5:
        return stream + framed(f"<Step{rng.choice('0123x')}>{noise.decode('latin-1')}</Step0 >")
    return stream + struct.pack("!I", len(noise) + 50) + noise        # promises more than it sends


def test_fuzzed_connections_do_not_stop_a_normal_mission(mock):
    rng = random.Random(1234)
    xml = mission_init(representative_mission())
    deadline = time.monotonic() + SECONDS
    sent = 0
    while time.monotonic() < deadline and sent < 3000:
        with socket.create_connection(("127.0.0.1", mock.port), timeout=5) as s:
            try:
                s.sendall(garbage(rng, xml))
                if rng.random() < 0.5:
                    s.settimeout(0.05)
                    s.recv(65536)
            except (OSError, socket.timeout):
                pass
        sent += 1
    assert mock.proc.poll() is None
    short = mission_init(representative_mission(MissionParts(time_limit_ms=500)))
    with Client(mock.port) as c:
        c.start(short, "after-fuzz:0:1:1")
        replies = [c.step("move 1") for _ in range(10)]
    assert [r.done for r in replies] == [0] * 9 + [1]
    assert "Traceback" not in mock.log_text() and "internal error" not in mock.log_text()
