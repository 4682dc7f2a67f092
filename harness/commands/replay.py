"""``clt replay RECORD``: re-run a recorded trial's missions and report where the game diverges."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from harness.commands.errors import EXIT_NOT_REACHED, EXIT_OK

MOCK_START_TIMEOUT = 15.0   # seconds: a mock starts a mission at once, or refuses it

log = logging.getLogger(__name__)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("replay", help="re-send a record's commands to a game and compare what comes back",
                       description="Start each recorded mission afresh, re-send the recorded commands step by "
                                   "step and report, per plan run, the first step where position, sightings, "
                                   "inventory or mission end differ. Exit 0 with no divergence, 5 with some.")
    p.add_argument("record", type=Path, help="a trial record (.jsonl.gz)")
    p.add_argument("--backend", choices=("mock", "malmo"), default="mock",
                   help="mock: a mock_minecraft started for the replay (with the recorded mock options); "
                        "malmo: a running Malmo client (default mock)")
    p.add_argument("--lag", type=int, metavar="TICKS", help="mock: observations this many ticks old "
                                                             "(default: as recorded on a mock, else 0)")
    p.add_argument("--ticks-per-step", type=int, metavar="N",
                   help="mock: game ticks per step (default: as recorded on a mock, else 1)")
    p.add_argument("--malmo", metavar="HOST:PORT", help="the Malmo client (default: the config's backend.malmo[0])")
    p.add_argument("--config", type=Path, help="config for backend.malmo and timeouts (default: built-in)")
    p.add_argument("--tolerance", type=float, default=0.01, metavar="BLOCKS",
                   help="position difference still counted as the same (default 0.01)")
    p.add_argument("--start-timeout", type=float, metavar="S",
                   help="seconds a mission may take to start before it counts as refused (default: 15 on the "
                        "mock, backend.start_timeout_s on Malmo, whose world generation takes a while)")
    p.add_argument("--partial", action="store_true", help="replay an incomplete record up to its last complete line")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from contextlib import nullcontext

    from harness.commands.records import open_record
    from harness.config import Config, ConfigError, load_config
    from harness.malmo.backends import mock_servers, parse_address
    from harness.malmo.client import MalmoEnvClient
    from harness.malmo.replay import replay_record

    if not args.tolerance >= 0:
        raise ConfigError(f"--tolerance: {args.tolerance!r} must be a number of blocks >= 0")
    record = open_record(args.record, args.partial)
    cfg = load_config(args.config) if args.config else Config()
    start_timeout = args.start_timeout
    if start_timeout is None:
        start_timeout = MOCK_START_TIMEOUT if args.backend == "mock" else cfg.backend.start_timeout_s
    if not start_timeout > 0:
        raise ConfigError(f"--start-timeout: {args.start_timeout!r} must be > 0")
    recorded = (record.header.get("meta") or {}).get("backend") or {}
    if args.backend == "mock":
        same = recorded.get("kind") == "mock"
        ticks, lag = (int(recorded.get("ticks_per_step", 1)), int(recorded.get("lag_ticks", 0))) if same else (1, 0)
        ticks = ticks if args.ticks_per_step is None else args.ticks_per_step
        lag = lag if args.lag is None else args.lag
        if ticks < 1 or lag < 0:
            raise ConfigError(f"--ticks-per-step {ticks} / --lag {lag}: need ticks per step >= 1 and lag >= 0")
        backend = mock_servers(1, ticks, lag)
        how = f"mock (ticks per step {ticks}, lag {lag})"
        if same and recorded.get("mock_clock", "stepped") != "stepped":
            log.warning("%s was recorded on a mock with its %s clock; replayed on a stepped one, it will diverge "
                        "where the world ran on between steps", args.record, recorded["mock_clock"])
    else:
        try:
            address = parse_address(args.malmo or cfg.backend.malmo[0])
        except ValueError as exc:
            raise ConfigError(f"--malmo: {exc}") from None
        backend = nullcontext([address])
        how = "malmo"
    missions = record.missions
    print(f"replaying {args.record}: trial {record.trial!r}, {len(missions)} mission(s), "
          f"{sum(len(m.steps) for m in missions)} steps, recorded on {recorded.get('kind', 'an unnamed backend')}"
          + (f"; INCOMPLETE: {record.problem}" if record.problem else ""))
    with backend as (address,):
        client = MalmoEnvClient(address.host, address.port, connect_timeout=cfg.backend.connect_timeout_s,
                                read_timeout=cfg.backend.read_timeout_s, start_timeout=start_timeout)
        with client:
            print(f"on {how} at {address}, tolerance {args.tolerance:g} blocks")
            results = replay_record(record, client, args.tolerance)
    diverged = [r for r in results if r.divergence is not None]
    for r in results:
        where = (f"run {r.run}, " if r.run is not None else "") + f"mission {r.mission}"
        d = r.divergence
        if d is None:
            print(f"{where}: identical over {r.steps_replayed}/{r.steps_recorded} steps "
                  f"(largest position difference {r.max_position_error:.3f} blocks)")
        else:
            step = "its start" if d.step == 0 else f"step {d.step}"
            print(f"{where}: DIVERGES at {step} (record line {d.line}): {d.what}: recorded {d.recorded}; "
                  f"replayed {d.replayed}")
    first = diverged[0] if diverged else None
    print(f"summary: {len(results)} mission(s) replayed, {len(results) - len(diverged)} identical, "
          f"{len(diverged)} diverged" + (f" (first: mission {first.mission}, step {first.divergence.step}, "
                                         f"{first.divergence.what})" if first and first.divergence else ""))
    return EXIT_NOT_REACHED if diverged else EXIT_OK
