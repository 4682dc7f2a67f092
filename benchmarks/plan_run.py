"""One full plan run over the six locations of the low map, in both motion modes, on the mock.

Prints game ticks, steps and wall seconds per run, and how the wall time splits between the
agent (everything in this process) and the mock (time spent waiting on its replies).

    python benchmarks/plan_run.py [--config configs/demo.yaml] [--seed 0] [--lag 0]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import mission_xml
from clt_world import World, load_world
from harness import PROJECT_ROOT
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import Config, load_config, with_overrides
from harness.malmo.backends import mock_servers


def benchmark_plan(world: World, cfg: Config, seed: int) -> list[PlanVisit]:
    """At each of the six locations of the low map the item nearest its middle (which the search
    passes) among those whose Malmo type stands for them alone, so it is seen only where it lies."""
    placed = mission_xml.item_placements(world, "low", seed, cfg.mission.placement)
    plan = []
    for loc in world.town.locations("low"):
        mx, mz = loc.middle
        mine = [p for p in placed if p.location == loc.name and p.malmo_type != "air"
                and len(world.items.names_of_type(p.malmo_type)) == 1]
        if mine:
            best = min(mine, key=lambda p: (p.x + 0.5 - mx) ** 2 + (p.z + 0.5 - mz) ** 2)
            plan.append(PlanVisit(loc.name, (best.name,)))
    return plan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "demo.yaml")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--lag", type=int, default=0, help="mock --lag (observations this many ticks old)")
    args = ap.parse_args()

    base = load_config(args.config)
    world = load_world(base.clt_dir)
    plan = benchmark_plan(world, base, args.seed)
    print(f"plan: {', '.join(f'{v.location}: {v.items[0]}' for v in plan)}")
    with mock_servers(1, lag_ticks=args.lag) as (address,):
        for motion in ("continuous", "teleport"):
            cfg = with_overrides(base, agent={"motion": motion})
            nav = navigator(world, cfg)
            build = mission_factory(world, cfg, map_name="low", seed=args.seed, summary="benchmark")
            with client_for(address, cfg) as client:
                t0 = time.perf_counter()
                r = run_plan(client, world, nav, map_name="low", plan=plan,
                             start=mission_xml.agent_start(world, args.seed), mission_for=build,
                             route_mode=cfg.agent.route, search_ticks=search_ticks(cfg))
                wall = time.perf_counter() - t0
            found = sum(len(s.found) for s in r.searches)
            print(f"{motion:>10}: success={r.success} found {found}/{len(plan)} route {'>'.join(r.route)}")
            print(f"{'':>10}  {r.ticks} game ticks ({r.ticks / 20:.0f} s game time), {r.steps} steps, "
                  f"{wall:.2f} s wall = {r.server_s:.2f} s mock + {wall - r.server_s:.2f} s agent; "
                  f"{r.steps / wall:.0f} steps/s, {r.ticks / 20 / wall:.0f}x real time; "
                  f"DistanceTravelled {r.distance_cm} cm, path {r.path_blocks:.0f} blocks; end: {r.end_reason}")


if __name__ == "__main__":
    main()
