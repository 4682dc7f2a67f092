"""What recording costs: record size and time, with and without the recorder, on the mock.

1. The six-location plan of ``plan_run.py`` in both motion modes, each ``--repeat`` times without
   a recorder, with one, and with one that keeps frames: per plan run, steps, record bytes (and per
   step), the recorder's own time (serialising, compressing, flushing) and the wall time with and
   without recording (best of the repeats).
2. Every trial of the config's grid (the demo grid by default), recorded as a sweep would
   (``open_trial_record`` / ``RecordingObserver`` / ``finish_record``): the records' sizes, and the
   wall time of the grid with and without recording.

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
from harness.experiment.recording import RecordingObserver, finish_record, open_trial_record
from harness.experiment.trial import MapContext, TrialSpec, run_trial
from harness.malmo.record import Recorder, read_record
from clt_world import load_world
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
        grid(base, world, address, Path(tmp), us_per_step=on[1] / steps * 1e6)


def grid(base, world, address, tmp: Path, us_per_step: float) -> None:
    """Every trial of the grid twice, without and with records; sizes and wall times."""
    cfg = with_overrides(base, experiment={"record": "trials"})
    g = cfg.grid
    specs = [TrialSpec(t, c, m, s) for m in g.maps for t in g.tasks for c in g.construals for s in g.seeds]
    contexts = {m: MapContext.build(cfg, world, m) for m in g.maps}
    walls, sizes, steps = {False: 0.0, True: 0.0}, [], 0
    for recording in (False, True):
        for spec in specs:
            rec = open_trial_record(cfg, tmp, f"{spec.task}/{spec.construal}/{spec.map}/{spec.seed}") \
                if recording else None
            with client_for(address, cfg) as client:
                client.recorder = rec
                t0 = time.perf_counter()
                row = run_trial(contexts[spec.map], spec, client,
                                observer=RecordingObserver(rec) if rec else None).row
                path = finish_record(rec, row.result == "success", "trials")
                walls[recording] += time.perf_counter() - t0
            if path is not None:
                sizes.append(path.stat().st_size)
                steps += sum(len(m.steps) for m in read_record(path).missions)
    total = sum(sizes)
    print(f"grid of {cfg.name!r}: {len(specs)} trials; records {total / 1024:.0f} KiB in all, "
          f"{total / len(sizes) / 1024:.1f} KiB per trial (largest {max(sizes) / 1024:.1f} KiB), "
          f"{total / steps:.0f} B/step over {steps} steps")
    print(f"{'':>10}  wall {walls[False]:.2f} s without records, {walls[True]:.2f} s with: "
          f"{(walls[True] - walls[False]) / len(specs) * 1000:+.0f} ms per trial (noise: the recorder's own "
          f"time at {us_per_step:.0f} us/step is {steps / len(sizes) * us_per_step / 1000:.0f} ms per trial)")


if __name__ == "__main__":
    main()
