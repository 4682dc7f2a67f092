"""Where a trial's time goes, on one worker: the agent's CPU and the mock's, per trial and per
game tick, and in teleport motion why the body jumps (each jump is a Step to the mock, with the
look-around's wide observation).

    python benchmarks/trial_costs.py [--config configs/paper.yaml] [--motion teleport] \\
        [--map high] [--seed 3] [--trials 20]

The slice is the first ``--trials`` (task, construal) pairs of the config's grid on one map and
seed, after one trial to warm the worker up (its caches, its mock's world). The agent runs in
this process and its mock in a process of its own, one after the other as a sweep's worker does,
so the two CPU times add up to the wall time when nothing else runs. The mock's CPU is read from
``/proc`` (Linux). The jumps are counted by wrapping ``Teleporting.finish``, the one place the
body jumps; their reasons:

- ``coverage``: the walker neared the edge of what the last look-around shows;
- ``moving items``: something in the look-around moves, so the body keeps in step, tick by tick;
- ``pickup``: the walker came within reach of picking an item up;
- ``leg end``: a leg is over (the body catches up with the walker);
- ``mission end``: the walker reached an exit marker or the time limit.
"""

from __future__ import annotations

import argparse
import itertools
import os
import sys
import time
from collections import Counter
from pathlib import Path

from harness import PROJECT_ROOT
from harness.agent.motion import TICK_REACH, Teleporting
from harness.config import load_config, with_overrides
from harness.experiment.trial import TrialSpec
from harness.experiment.worker import TrialWorker

JUMPS: Counter[str] = Counter()


def counting(finish):
    """``Teleporting.finish``, counting the jumps it makes by their reason."""
    def wrapped(self: Teleporting, picking_up: bool = False) -> None:
        if not self.at_body:
            m = self.model
            if sys._getframe(1).f_code is not Teleporting.command.__code__:
                why = "leg end"
            elif picking_up:
                why = "pickup"
            elif not self.look.settled:
                why = "moving items"
            elif not self.look.covers(m.x, m.z, TICK_REACH):
                why = "coverage"
            else:
                why = "mission end"
            JUMPS[why] += 1
        return finish(self, picking_up)
    return wrapped


def cpu_seconds(pid: int) -> float | None:
    """A process's user + system CPU, from /proc; None where there is none."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "paper.yaml")
    ap.add_argument("--motion", default="teleport")
    ap.add_argument("--map", default="high")
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--trials", type=int, default=20)
    args = ap.parse_args()

    cfg = with_overrides(load_config(args.config), backend={"kind": "mock"}, agent={"motion": args.motion})
    pairs = list(itertools.product(cfg.grid.tasks, cfg.grid.construals))
    specs = [TrialSpec(task, construal, args.map, args.seed) for task, construal in pairs[:args.trials + 1]]
    Teleporting.finish = counting(Teleporting.finish)
    worker = TrialWorker(cfg, None)
    try:
        worker.run(specs[0])
        JUMPS.clear()
        mock = worker.server.process.pid
        mock0, agent0, wall0 = cpu_seconds(mock), time.process_time(), time.perf_counter()
        ticks = succeeded = 0
        for spec in specs[1:]:
            row = worker.run(spec).row
            ticks += row["ticks"]
            succeeded += row["result"] == "success"
        wall, agent = time.perf_counter() - wall0, time.process_time() - agent0
        mock1 = cpu_seconds(mock)
    finally:
        worker.close()
    n = len(specs) - 1
    print(f"{n} trials ({args.motion}, map {args.map}, seed {args.seed}), {succeeded} succeeded, "
          f"{ticks / n:.0f} game ticks a trial")
    print(f"  wall   {wall / n:.3f} s a trial")
    print(f"  agent  {agent / n:.3f} s CPU a trial, {agent / ticks * 1e6:.1f} us a tick")
    if mock0 is not None and mock1 is not None:
        print(f"  mock   {(mock1 - mock0) / n:.3f} s CPU a trial, {(mock1 - mock0) / ticks * 1e6:.1f} us a tick")
    if JUMPS:
        total = sum(JUMPS.values())
        print(f"  jumps  {total / n:.1f} a trial, one per {ticks / total:.1f} ticks:")
        for why, count in JUMPS.most_common():
            print(f"    {why:<13} {count / n:7.1f}  ({count / total:.0%})")


if __name__ == "__main__":
    main()
