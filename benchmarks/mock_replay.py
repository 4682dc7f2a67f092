"""The mock's CPU per Step on a real trial's traffic, and a digest of what it answered.

A trial record (``clt trial ... --record FILE``) holds each mission's XML, its token and every
Step's commands. This replays them into in-process missions (no socket, no agent), as a session
would run them: one empty Step first (the client's wait for a position, which the record leaves
out), then the recorded commands. It prints the best CPU time of ``--repeat`` runs per Step, and
the SHA-256 of all the observation JSON the mock wrote, so that a change meant only to save time
can be shown to answer byte for byte the same (run it before and after, compare the digests):

    python -m harness trial --config configs/paper.yaml --task cake --construal clustering --map high \\
        --seed 3 --backend mock --record /tmp/cake.jsonl.gz
    python benchmarks/mock_replay.py /tmp/cake.jsonl.gz [--repeat 5] [--check]

``--check`` also compares every answer with the observation the record holds (parsed JSON).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import time
from pathlib import Path

from harness.malmo.client import mission_init_document
from harness.malmo.record import read_record
from mock_minecraft.blocks import BlockRegistry
from mock_minecraft.mission import parse_mission_init
from mock_minecraft.simulation import Mission, RunOptions


def replay(record, registry: BlockRegistry) -> list[str]:
    """Every recorded Step's observation JSON as the mock writes it now."""
    out: list[str] = []
    for mission in record.missions:
        experiment, role, reset = mission.token.split(":")[:3]
        document = mission_init_document(mission.xml, experiment)
        spec = parse_mission_init(document if isinstance(document, bytes) else document.encode(), int(role))
        running = Mission(spec, registry, RunOptions(), seed=f"{experiment}:{role}:{reset}")   # the session's seed
        running.step("")
        out.extend(running.step("\n".join(step.commands)) for step in mission.steps)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record", type=Path)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--check", action="store_true", help="compare with the observations the record holds")
    args = ap.parse_args()
    record = read_record(args.record)
    registry = BlockRegistry()
    answers = replay(record, registry)            # also warms the world cache, as a long-lived mock's
    best = min(_timed(record, registry) for _ in range(args.repeat))
    steps = len(answers)
    print(f"{args.record.name}: {len(record.missions)} missions, {steps} steps; best of {args.repeat}: "
          f"{best:.2f} s CPU, {best / steps * 1e6:.0f} us a step (mission starts included)")
    digest = hashlib.sha256("\n".join(answers).encode()).hexdigest()
    print(f"observation digest {digest}")
    if args.check:
        recorded = [step.obs for mission in record.missions for step in mission.steps]
        differ = sum(1 for text, obs in zip(answers, recorded) if (json.loads(text) if text else None) != obs)
        print(f"differ from the record: {differ} of {steps}")
        return 1 if differ else 0
    return 0


def _timed(record, registry: BlockRegistry) -> float:
    t0 = time.process_time()
    replay(record, registry)
    return time.process_time() - t0


if __name__ == "__main__":
    raise SystemExit(main())
