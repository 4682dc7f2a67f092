"""Steps per second of mock_minecraft, and where a step's time goes.

    python benchmarks/mock_steps.py [--steps N] [--malmoenv-steps N] [--profile]

The mission is a town-sized one: ~100k blocks of walls, 750 dropped items, FullStats +
NearbyEntities (3x1x3) + Grid (7x3x7) + FullInventory, a 32x24 VideoProducer. The agent walks in a
wide circle ("move 1", "turn 0.05"), so it meets walls, slides, sees and picks up items.

Clients: our style (each request in one write, a minimal loop here), one and two at once (two
processes, each with its own mission on the same server), then Malmo's own malmoenv client
walking the same circle. Each figure is the median of ``--repeat`` runs (this 2-core machine's
timings vary by tens of percent from run to run), with the range.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import multiprocessing
import pstats
import random
import socket
import statistics
import struct
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from mock_client import MockProcess  # noqa: E402
from mock_missions import FLOOR_Y, MissionParts, mission_init, representative_mission  # noqa: E402

SPAN = 300          # the town is SPAN x SPAN blocks around the origin
SPACING = 6         # walls every 6 blocks, 4 of each 6 blocks walled (gaps to walk through)
WALL_HEIGHT = 5


def town_parts(seed: int = 7) -> MissionParts:
    rng = random.Random(seed)
    half = SPAN // 2
    walls = []
    for line in range(-half, half, SPACING):
        for start in range(-half, half, SPACING):
            walls.append((start + 2, FLOOR_Y, line, start + 5, FLOOR_Y + WALL_HEIGHT - 1, line, "stone"))
            walls.append((line, FLOOR_Y, start + 2, line, FLOOR_Y + WALL_HEIGHT - 1, start + 5, "planks"))
    items = [(rng.randrange(-half, half), FLOOR_Y, rng.randrange(-half, half), rng.choice(("diamond", "apple", "book")))
             for _ in range(750)]
    return MissionParts(placement=(3.5, FLOOR_Y, 3.5, 0.0, 0.0), walls=walls, items=items, blocks=[],
                        time_limit_ms=10 ** 9, markers=[(10 ** 6, FLOOR_Y, 0, 0.5)])


def town_xml() -> str:
    return representative_mission(town_parts())


def framed(data: bytes) -> bytes:
    return struct.pack("!I", len(data)) + data


class OneWriteClient:
    """The harness's way: every request in one write; replies read through one buffer."""

    def __init__(self, port: int):
        self.sock = socket.create_connection(("127.0.0.1", port))
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = bytearray()
        self.sock.sendall(framed(b"<MalmoEnv0.37.0/>"))

    def _messages(self, count: int) -> list[bytes]:
        out, pos = [], 0
        while len(out) < count:
            while len(self.buf) - pos < 4 or len(self.buf) - pos - 4 < struct.unpack_from("!I", self.buf, pos)[0]:
                chunk = self.sock.recv(65536)
                if not chunk:
                    raise ConnectionError("closed")
                self.buf += chunk
            (n,) = struct.unpack_from("!I", self.buf, pos)
            out.append(bytes(self.buf[pos + 4:pos + 4 + n]))
            pos += 4 + n
        del self.buf[:pos]
        return out

    def start(self, xml: bytes, token: str) -> None:
        self.sock.sendall(framed(xml) + framed(token.encode()))
        started, _ = self._messages(2)
        assert struct.unpack("!i", started)[0] == 1

    def step(self, actions: bytes) -> tuple[bytes, bytes]:
        self.sock.sendall(framed(b"<Step0>" + actions + b"</Step0 >") + framed(b""))
        frame, status, info, _ = self._messages(4)
        return status, info


WALK = "move 1\nturn 0.05"       # the first step's commands; then empty steps


def run_client(port: int, steps: int, token: str, queue=None) -> float:
    client = OneWriteClient(port)
    client.start(mission_init(town_xml()), token)
    client.step(WALK.encode())
    start = time.perf_counter()
    for _ in range(steps):
        client.step(b"")
    rate = steps / (time.perf_counter() - start)
    if queue is not None:
        queue.put(rate)
    return rate


def two_clients(port: int, steps: int) -> list[float]:
    queue = multiprocessing.Queue()
    procs = [multiprocessing.Process(target=run_client, args=(port, steps, f"bench{i}:0:1:1", queue))
             for i in range(2)]
    for p in procs:
        p.start()
    rates = [queue.get(timeout=600) for _ in procs]
    for p in procs:
        p.join()
    return rates


def malmoenv_rate(port: int, steps: int) -> float:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import malmoenv
    env = malmoenv.make()
    env.init(town_xml(), port, exp_uid=f"bench-malmoenv-{time.monotonic_ns()}",
             action_space=malmoenv.core.StringActionSpace())
    env.reset()
    env.step(WALK)
    start = time.perf_counter()
    for _ in range(steps):
        env.step("")
    rate = steps / (time.perf_counter() - start)
    env.close()
    return rate


def fresh_mission():
    """A started town mission in process, walking (dropped items despawn after 6000 ticks, so
    every measurement below starts a new one and stays under that)."""
    from mock_minecraft.blocks import BlockRegistry
    from mock_minecraft.mission import parse_mission_init
    from mock_minecraft.simulation import Mission, RunOptions

    mission = Mission(parse_mission_init(mission_init(town_xml()), 0), BlockRegistry(), RunOptions(),
                      seed="breakdown")
    mission.step(WALK)
    return mission


def breakdown(steps: int, profile: bool) -> tuple[float, bytes]:
    """Time the simulation in process (no sockets); returns (idle-gap step time, a Step reply)."""
    t0 = time.perf_counter()
    mission = fresh_mission()
    build = time.perf_counter() - t0
    print(f"mission build (parse + {len(mission.world.edits)} blocks + {mission.items.count} items): "
          f"{build * 1000:.0f} ms")
    t0 = time.perf_counter()
    for _ in range(steps):
        mission._tick()
    tick = (time.perf_counter() - t0) / steps
    t0 = time.perf_counter()
    for _ in range(steps):
        mission.observation()
    observe = (time.perf_counter() - t0) / steps
    mission, gapped = fresh_mission(), 0.0
    for _ in range(steps):
        time.sleep(0.0001)               # a client round trip's idle time: caches and clocks cool
        t0 = time.perf_counter()
        mission.step("")
        gapped += time.perf_counter() - t0
    gapped /= steps
    print(f"simulation per step, in process: game tick {tick * 1e6:.1f} us + observation JSON {observe * 1e6:.1f} us "
          f"({len(mission.observation())} bytes) in a tight loop; {gapped * 1e6:.1f} us a step when each "
          f"follows a 0.1 ms idle gap, as steps do behind a socket")
    if profile:
        mission, profiler = fresh_mission(), cProfile.Profile()
        profiler.enable()
        for _ in range(steps):
            mission.step("")
        profiler.disable()
        out = io.StringIO()
        pstats.Stats(profiler, stream=out).sort_stats("tottime").print_stats(12)
        print("cProfile of Mission.step, top entries by own time:")
        print("\n".join(line for line in out.getvalue().splitlines() if line.strip())[-1600:])
    info = mission.observation().encode()
    reply = (framed(mission.frames.frame) + struct.pack("!Idbb", 10, 0.0, 0, 1) + framed(info) + framed(b""))
    return gapped, reply


def _stub_server(listener: socket.socket, reply: bytes) -> None:
    """Reads requests as the mock does (its MessageReader, same polling) and sends ``reply``."""
    from mock_minecraft.framing import MessageReader, PeerClosed, tune

    conn, _ = listener.accept()
    tune(conn)
    reader = MessageReader(conn, spin=200e-6)
    try:
        while True:
            reader.read()                    # the Step
            reader.read()                    # its turn key
            conn.sendall(reply)
    except PeerClosed:
        pass


def socket_floor(reply: bytes, steps: int) -> float:
    """Round trips/s against a stub that answers every request with a canned Step reply."""
    listener = socket.create_server(("127.0.0.1", 0))
    stub = multiprocessing.Process(target=_stub_server, args=(listener, reply), daemon=True)
    stub.start()
    client = OneWriteClient(listener.getsockname()[1])
    start = time.perf_counter()
    for _ in range(steps):
        client.step(b"")
    rate = steps / (time.perf_counter() - start)
    client.sock.close()
    stub.join(5)
    listener.close()
    return rate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=5000,
                    help="steps per run (under 6000, when the drawn items despawn)")
    ap.add_argument("--malmoenv-steps", type=int, default=5000)
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (median reported)")
    ap.add_argument("--profile", action="store_true", help="also print cProfile's top entries")
    args = ap.parse_args()

    sim, reply = breakdown(min(args.steps, 5000), args.profile)
    print(f"server: python -m mock_minecraft with its defaults (--spin-us 200)")

    def summary(rates: list[float]) -> str:
        return f"{statistics.median(rates):,.0f} steps/s (runs: {', '.join(f'{r:,.0f}' for r in rates)})"

    floor = [socket_floor(reply, args.steps) for _ in range(args.repeat)]
    print(f"socket floor, a stub that reads like the mock and sends a canned {len(reply)}-byte Step reply: "
          f"{summary(floor)}; {1e6 / statistics.median(floor):.0f} us a round trip")
    server = MockProcess("--log-level", "WARNING")
    try:
        one = [run_client(server.port, args.steps, f"bench:0:{i + 1}:1") for i in range(args.repeat)]
        per_step = 1e6 / statistics.median(one)
        floor_us = 1e6 / statistics.median(floor)
        print(f"1 client, one write per request: {summary(one)}; {per_step:.0f} us a step: ~{floor_us:.0f} us "
              f"sockets and client (the floor above), the other ~{per_step - floor_us:.0f} us the mock's "
              f"simulation and protocol code")
        pairs = [sum(two_clients(server.port, args.steps)) for _ in range(args.repeat)]
        print(f"2 clients at once (separate processes, one mission each), total: {summary(pairs)}")
        official = [malmoenv_rate(server.port, args.malmoenv_steps) for _ in range(args.repeat)]
        print(f"1 malmoenv 0.0.8 client (two sendall calls per message): {summary(official)}")
    finally:
        server.stop()


if __name__ == "__main__":
    main()
