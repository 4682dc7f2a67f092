"""What recording a plan run costs: record size and time, with and without the recorder, on the mock.

Runs the six-location plan of ``plan_run.py`` in both motion modes, each ``--repeat`` times without
a recorder, with one, and with one that keeps frames, and prints per plan run: steps, record bytes
(and per step), the recorder's own time (serialising, compressing, flushing) and the wall time
with and without recording (best of the repeats).

    python benchmarks/record_cost.py [--config configs/demo.yaml] [--seed 0] [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import mission_xml
from harness import PROJECT_ROOT
from harness.agent.plan_run import run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import load_config, with_overrides
from harness.malmo.backends import mock_servers
from harness.malmo.record import Recorder, read_record
from harness.world import load_world
from plan_run import benchmark_plan


class TimedRecorder(Recorder):
    """A recorder that adds up the time spent in its own writing and flushing."""

    spent = 0.0

    def _write_line(self, line, flush):
        t0 = time.perf_counter()
        super()._write_line(line, flush)
        self.spent += time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "demo.yaml")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    base = load_config(args.config)
    world = load_world(base.clt_dir)
    plan = benchmark_plan(world, base, args.seed)
    start = mission_xml.agent_start(world, args.seed)
    print(f"plan: {', '.join(v.location for v in plan)} (one item each); best of {args.repeat}")
    with mock_servers(1) as (address,), tempfile.TemporaryDirectory() as tmp:
        for motion in ("continuous", "teleport"):
            cfg = with_overrides(base, agent={"motion": motion})
            nav = navigator(world, cfg)
            build = mission_factory(world, cfg, map_name="low", seed=args.seed, summary="benchmark")
            figures: dict[str, list[tuple[float, float, int, int]]] = {"off": [], "on": [], "frames": []}
            for k in range(args.repeat):
                for mode in figures:
                    path = Path(tmp) / f"{motion}-{mode}-{k}.jsonl.gz"
                    rec = None if mode == "off" else TimedRecorder(path, trial="benchmark", frames=mode == "frames")
                    with client_for(address, cfg) as client:
                        client.recorder = rec
                        t0 = time.perf_counter()
                        r = run_plan(client, world, nav, map_name="low", plan=plan, start=start, mission_for=build,
                                     route_mode=cfg.agent.route, search_ticks=search_ticks(cfg))
                        if rec is not None:
                            rec.close()
                        wall = time.perf_counter() - t0
                    size = path.stat().st_size if rec is not None else 0
                    figures[mode].append((wall, rec.spent if rec else 0.0, size, r.steps))
            off, on, frames = (min(figures[m]) for m in ("off", "on", "frames"))
            steps = on[3]
            lines = read_record(path).missions[0].steps
            assert len(lines) == steps
            print(f"{motion:>10}: {steps} steps; record {on[2] / 1024:.1f} KiB ({on[2] / steps:.0f} B/step), "
                  f"with frames {frames[2] / 1024:.1f} KiB ({frames[2] / steps:.0f} B/step)")
            print(f"{'':>10}  recorder's own time {on[1] * 1000:.1f} ms ({on[1] / steps * 1e6:.0f} us/step, "
                  f"{on[1] / on[0]:.1%} of the run); wall {off[0]:.3f} s without, {on[0]:.3f} s with, "
                  f"{frames[0]:.3f} s with frames")


if __name__ == "__main__":
    main()
