"""Time of one planning session (construe every level, enumerate, score, pool) for every
construal method, map and paper task: on the initial beliefs, and after ten failed runs (each
taking the session's top plan and failing every one of its searches).

    python benchmarks/plan_cycle.py [--config configs/paper.yaml] [--expansion paper|authors]

Prints median and worst milliseconds per method and map, the worst overall, and how many
depths hit the plan cap.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from clt_world import load_world
from harness import PROJECT_ROOT
from harness.config import load_config, with_overrides
from harness.construal import construe, initial_beliefs
from harness.construal.beliefs import Facts
from harness.experiment.trial import MapContext, level_values, planner_settings
from harness.planning import Level, plan_session

METHODS = ("none", "direct", "similarity", "clustering")


def session(ctx: MapContext, method: str, task: str, facts: Facts, seed: int = 0):
    params, knowledge = ctx.params, ctx.knowledge
    settings = planner_settings(ctx.cfg, method, len(knowledge.locations), params, ctx.tie_order)
    values = level_values(method, params)
    beliefs = initial_beliefs(knowledge)
    t0 = time.perf_counter()
    levels = [Level(k, values[k], construe(method, beliefs, facts, k, knowledge, params))
              for k in range(params.levels(method))]
    result = plan_session(levels, task, ctx.recipes, frozenset(), settings, seed)
    return result, (time.perf_counter() - t0) * 1000


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "paper.yaml")
    ap.add_argument("--expansion", choices=("paper", "authors"), help="override trial.expansion")
    args = ap.parse_args()
    cfg = load_config(args.config)
    if args.expansion:
        cfg = with_overrides(cfg, trial={"expansion": args.expansion})
    world = load_world(cfg.clt_dir)
    print(f"config {cfg.source}: expansion {cfg.trial.expansion}, scoring {cfg.trial.scoring}, "
          f"plan cap {cfg.trial.plan_cap}")
    print(f"{'method':<11} {'map':<7} {'initial med/worst ms':>21} {'after 10 fails med/worst ms':>28} "
          f"{'capped depths':>14}")
    worst_all = 0.0
    for map_name in ("low", "medium", "high"):
        ctx = MapContext.build(cfg, world, map_name)
        for method in METHODS:
            initial, later, capped = [], [], 0
            for task in cfg.grid.tasks:
                s, ms = session(ctx, method, task, Facts())
                initial.append(ms)
                capped += s.capped_depths
                facts = Facts()
                for _ in range(10):
                    if not s.ranked:
                        break
                    for loc, items in s.ranked[0].visits:
                        for item in items:
                            facts = facts.with_failed_search(item, loc)
                    s, ms = session(ctx, method, task, facts)
                    capped += s.capped_depths
                later.append(ms)
            worst_all = max(worst_all, *initial, *later)
            print(f"{method:<11} {map_name:<7} {statistics.median(initial):>10.1f} / {max(initial):>8.1f} "
                  f"{statistics.median(later):>15.1f} / {max(later):>10.1f} {capped:>14d}")
    print(f"worst planning session: {worst_all:.1f} ms (target 50 ms)")


if __name__ == "__main__":
    main()
