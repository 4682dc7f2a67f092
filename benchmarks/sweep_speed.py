"""Wall time of a grid slice under variants of the backend settings, and whether outcomes change.

Each variant (``--variant NAME KEY=VALUE ...``, repeatable; the first is the reference) sweeps the
same slice into a store of its own under ``--out``, from empty, and prints its wall time on
``--workers`` workers. Every other variant's trials are compared with the reference's on their
whole outcome (result, ticks, distance, plan runs, observations): a setting that only saves time
must leave all of them alone.

    python benchmarks/sweep_speed.py --motion continuous --maps high --seeds 3 \\
        --variant polling backend.mock_spin_us=200 --variant sleeping backend.mock_spin_us=0

The whole paper grid: ``--seeds 0 1 2 3 4 5 6 7 8 9`` and no ``--maps``.
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path

from harness import PROJECT_ROOT
from harness.config import config_hash, load_config, with_overrides
from harness.experiment.store import ResultStore
from harness.experiment.sweep import run_sweep

#: The row fields a trial's outcome is compared on (wall-clock fields left out).
OUTCOME = ("result", "ticks", "distance_cm", "plan_runs", "observations")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "paper.yaml")
    ap.add_argument("--motion", choices=("continuous", "teleport"), default="teleport")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--maps", nargs="+", help="default: the config's")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("/tmp/sweep-speed"))
    ap.add_argument("--variant", nargs="+", action="append", metavar=("NAME", "KEY=VALUE"), required=True)
    args = ap.parse_args()

    grid: dict = {"seeds": args.seeds}
    if args.maps:
        grid["maps"] = args.maps
    reference: dict[tuple, tuple] | None = None
    for name, *overrides in args.variant:
        cfg = with_overrides(load_config(args.config, overrides), backend={"kind": "mock"},
                             agent={"motion": args.motion}, grid=grid)
        out = args.out / name
        shutil.rmtree(out, ignore_errors=True)
        t0 = time.perf_counter()
        summary = run_sweep(cfg, out, workers=args.workers)
        wall = time.perf_counter() - t0
        with ResultStore(out, readonly=True) as store:
            rows = {(r["map"], r["seed"], r["task"], r["construal"]): tuple(r[f] for f in OUTCOME)
                    for r in store.rows(config_hash(cfg))}
        line = (f"{name:<12} {' '.join(overrides) or '(config as is)'}: {summary.done} trials, "
                f"{summary.succeeded} succeeded, {wall:.1f} s wall on {args.workers} worker(s)")
        if reference is None:
            reference = rows
        else:
            same = sum(reference.get(k) == v for k, v in rows.items())
            line += f"; outcomes identical to {args.variant[0][0]}'s on {same} of {len(rows)}"
        print(line, flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
