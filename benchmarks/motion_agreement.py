"""Teleport against walking, trial by trial: the same grid slice swept in both motion modes.

Each mode's trials go into a results store of its own under ``--out`` (``continuous/`` and
``teleport/``), so an interrupted run resumes and a finished one is only read again. Prints the
wall time of each sweep, success per mode overall and per map (and per construal), how many
trials agree on success, how many on their whole outcome (ticks, distance, plan runs and
observations too) and how many on their whole row (each plan run's path, end and finds too), and,
with ``--list``, the trials that disagree on success.

    python benchmarks/motion_agreement.py [--config configs/paper.yaml] [--seeds 0 1] [--maps low medium high]
                                          [--tasks ...] [--workers 2] [--out /tmp/motion-agreement] [--list]
                                          [--set KEY=VALUE ...]

The whole paper grid: ``--seeds 0 1 2 3 4 5 6 7 8 9``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

from harness import PROJECT_ROOT
from harness.config import config_hash, load_config, with_overrides
from harness.experiment.store import ResultStore
from harness.experiment.sweep import run_sweep

MODES = ("teleport", "continuous")      # the quick one first
#: The row fields a trial's outcome is compared on, beyond success (wall-clock fields left out).
OUTCOME = ("result", "ticks", "distance_cm", "plan_runs", "observations")
#: The row fields whole rows are compared without: the motion itself (and the condition's hash and
#: trial id it enters), the code version and the wall clock's.
NOT_COMPARED = frozenset({"motion", "config_hash", "trial_id", "code_version", "record", "start_time", "end_time",
                          "plan_time_s", "run_time_s", "total_time_s"})


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "paper.yaml")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--maps", nargs="+", help="default: the config's")
    ap.add_argument("--tasks", nargs="+", help="default: the config's")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("/tmp/motion-agreement"))
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--list", action="store_true", help="list the trials on which the modes disagree")
    args = ap.parse_args()

    grid = {"seeds": args.seeds}
    if args.maps:
        grid["maps"] = args.maps
    if args.tasks:
        grid["tasks"] = args.tasks
    base = with_overrides(load_config(args.config, args.overrides), backend={"kind": "mock"}, grid=grid)
    results: dict[str, dict[tuple, bool]] = {}
    outcomes: dict[str, dict[tuple, tuple]] = {}
    whole: dict[str, dict[tuple, dict]] = {}
    for mode in MODES:
        cfg = with_overrides(base, agent={"motion": mode})
        out = args.out / mode
        t0 = time.perf_counter()
        summary = run_sweep(cfg, out, workers=args.workers)
        print(f"{mode:<11} {summary.done} trial(s) run, {summary.skipped} already stored: "
              f"{time.perf_counter() - t0:.1f} s wall on {args.workers} worker(s)", flush=True)
        with ResultStore(out, readonly=True) as store:
            rows = {(r["map"], r["seed"], r["task"], r["construal"]): r for r in store.rows(config_hash(cfg))}
        results[mode] = {k: r["result"] == "success" for k, r in rows.items()}
        outcomes[mode] = {k: tuple(r[f] for f in OUTCOME) for k, r in rows.items()}
        whole[mode] = {k: {f: v for f, v in r.items() if f not in NOT_COMPARED} for k, r in rows.items()}
    keys = sorted(set(results["continuous"]) & set(results["teleport"]))
    if not keys:
        print("no trial finished in both modes", file=sys.stderr)
        return 1
    walk, hop = results["continuous"], results["teleport"]
    agree = sum(walk[k] == hop[k] for k in keys)
    print(f"\n{len(keys)} trials in both modes: agree on {agree} ({100 * agree / len(keys):.1f} %); success "
          f"continuous {sum(walk[k] for k in keys)} ({100 * sum(walk[k] for k in keys) / len(keys):.1f} %), "
          f"teleport {sum(hop[k] for k in keys)} ({100 * sum(hop[k] for k in keys) / len(keys):.1f} %)")
    same = sum(outcomes["continuous"][k] == outcomes["teleport"][k] for k in keys)
    print(f"identical outcomes ({', '.join(OUTCOME)}): {same} of {len(keys)}")
    same_rows = sum(whole["continuous"][k] == whole["teleport"][k] for k in keys)
    print(f"identical rows (every field, each plan run's path, end and finds too, but the motion, "
          f"the code version and the wall clock's): {same_rows} of {len(keys)}")
    for index, label in ((0, "map"), (3, "construal")):
        split: dict[str, list[tuple]] = defaultdict(list)
        for k in keys:
            split[k[index]].append(k)
        print(f"\n{label:<11} {'trials':>6} {'agree %':>8} {'continuous %':>13} {'teleport %':>11} {'diff pts':>9}")
        for value, ks in split.items():
            c, t = 100 * sum(walk[k] for k in ks) / len(ks), 100 * sum(hop[k] for k in ks) / len(ks)
            print(f"{value:<11} {len(ks):>6} {100 * sum(walk[k] == hop[k] for k in ks) / len(ks):>8.1f} "
                  f"{c:>13.1f} {t:>11.1f} {t - c:>+9.1f}")
    if args.list:
        print()
        for k in keys:
            if walk[k] != hop[k]:
                print(f"disagree: {k[0]} seed {k[1]} {k[2]!r} {k[3]}: continuous "
                      f"{'success' if walk[k] else 'failure'}, teleport {'success' if hop[k] else 'failure'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
