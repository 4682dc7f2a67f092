"""How often our planner (``trial.expansion: authors``) runs the plans the authors' own
``plan()``/``review()`` would, on the paper's data: 3 maps x 4 construal methods x 10 paper tasks,
on the initial beliefs and on random fact states, with 3 tie seeds each.

    python benchmarks/authors_planner.py [--config configs/paper.yaml] [--states 9] [--plans N]

Their procedure is re-derived plainly in tests/authors_plan.py (every plan by itertools.product
in conceptnet.xlsx's location order, no early cut). A random fact state fails searches of a
random share of the (item, location) pairs the most abstract level predicts for the items of the
task's recipe expansion, and adds up to two sightings of those items at random locations; each
is drawn from a generator seeded by its map, method, task and number. The same predictions go to
both planners. Prints, per map and method, the sessions whose first ``trial.plans_per_replan``
plans (``--plans`` overrides it) agree (the same plans in the same order), those that differ only in tied plans (the same scores), those
whose scores differ, and the sessions where neither has a plan; then the totals.
"""

from __future__ import annotations

import argparse
import random
import sys
import zlib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from authors_plan import as_column, their_plans, their_ranking  # noqa: E402
from harness.config import load_config, with_overrides  # noqa: E402
from harness.construal import construe, initial_beliefs  # noqa: E402
from harness.construal.beliefs import Facts  # noqa: E402
from harness.experiment.trial import MapContext, level_values, planner_settings  # noqa: E402
from harness.planning import Level, expansion_depths, plan_session  # noqa: E402
from clt_world import load_world  # noqa: E402

METHODS = ("none", "direct", "similarity", "clustering")
SEEDS = (0, 1, 2)


def random_facts(ctx: MapContext, method: str, task: str, number: int) -> Facts:
    """A fact state drawn from a generator seeded by (map, method, task, number)."""
    rng = random.Random(zlib.crc32(f"{ctx.map_name}|{method}|{task}|{number}".encode()))
    knowledge, params = ctx.knowledge, ctx.params
    items = sorted({i for d in expansion_depths(ctx.recipes, task, ctx.cfg.trial.max_expansions) for i in d})
    widest = construe(method, initial_beliefs(knowledge), Facts(), params.levels(method) - 1, knowledge, params)
    share = rng.uniform(0.1, 0.9)
    facts = Facts()
    for item in items:
        for loc in widest.locations_of(item):
            if rng.random() < share:
                facts = facts.with_failed_search(item, loc)
    for _ in range(rng.randint(0, 2)):
        facts = facts.with_sighting(rng.choice(items), rng.choice(knowledge.locations))
    return facts


def compare(ctx: MapContext, method: str, task: str, facts: Facts, n_plans: int) -> Counter:
    knowledge, params, cfg = ctx.knowledge, ctx.params, ctx.cfg
    values = level_values(method, params)
    settings = planner_settings(cfg, method, len(knowledge.locations), params, ctx.tie_order)
    levels = [Level(k, values[k], construe(method, initial_beliefs(knowledge), facts, k, knowledge, params))
              for k in range(params.levels(method))]
    items = sorted(ctx.recipes.order, key=ctx.recipes.order.__getitem__)
    p_loc = ctx.tie_order or knowledge.locations
    planned = their_plans([(lv.predictions.to_dict(), lv.value) for lv in levels], task,
                          ctx.recipes.ingredients, items, p_loc)
    out: Counter = Counter()
    for seed in SEEDS:
        session = plan_session(levels, task, ctx.recipes, frozenset(), settings, seed)
        ours = [as_column(p.visits, p.score, p_loc) for p in session.ranked[:n_plans]]
        theirs = their_ranking(planned, seed)[:n_plans]
        if not ours and not theirs:
            out["no plan"] += 1
        elif ours == theirs:
            out["agree"] += 1
        elif [c.score for c in ours] == [c.score for c in theirs]:
            out["tie broken differently"] += 1
        else:
            out["scores differ"] += 1
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=ROOT / "configs" / "paper.yaml")
    ap.add_argument("--states", type=int, default=9, help="random fact states per map, method and task")
    ap.add_argument("--plans", type=int, help="override trial.plans_per_replan: the first plans that must agree")
    args = ap.parse_args()
    cfg = load_config(args.config)
    if args.plans:
        cfg = with_overrides(cfg, trial={"plans_per_replan": args.plans})
    n_plans = cfg.trial.plans_per_replan
    world = load_world(cfg.clt_dir)
    kinds = ("agree", "tie broken differently", "scores differ", "no plan")
    print(f"config {cfg.source}: expansion {cfg.trial.expansion}, scoring {cfg.trial.scoring}, "
          f"first {n_plans} plan(s) (plans per replan) compared, "
          f"initial + {args.states} random fact states, seeds {SEEDS}")
    print(f"{'map':<7} {'method':<11} " + " ".join(f"{k:>22}" for k in kinds))
    total: Counter = Counter()
    for map_name in cfg.grid.maps:
        ctx = MapContext.build(cfg, world, map_name)
        for method in METHODS:
            counts: Counter = Counter()
            for task in cfg.grid.tasks:
                states = [Facts()] + [random_facts(ctx, method, task, n) for n in range(args.states)]
                for facts in states:
                    counts += compare(ctx, method, task, facts, n_plans)
            total += counts
            print(f"{map_name:<7} {method:<11} " + " ".join(f"{counts[k]:>22d}" for k in kinds))
    planned = sum(total[k] for k in kinds[:3])
    print(f"{total['agree']} of {planned} planning sessions with a plan agree "
          f"({total['tie broken differently']} ties broken differently, {total['scores differ']} with other "
          f"scores; {total['no plan']} without a plan on either side)")


if __name__ == "__main__":
    main()
