"""The agent under real-client timing: the mock's stepped clock against its free (wall-clock) one.

1. Agreement: oracle plan runs (a one-location plan to where ``mission_xml.item_placements`` put
   an item) on a stepped mock and on a free one at ``--ms-per-tick``; prints, item by item, whether
   the item was found on each, and the share of items where the two agree.
2. The wall time of a walk across the town (``--across``) at MsPerTick 50 (real time) and 5.

    python benchmarks/free_clock.py [--config configs/demo.yaml] [--map low] [--seed 0] [--items 30]
        [--motion continuous] [--ms-per-tick 5] [--jitter 0.2] [--across farm,garden] [--skip-walks]
"""

from __future__ import annotations

import argparse
import random
import time
from pathlib import Path

import mission_xml
from clt_world import World, load_world
from harness import PROJECT_ROOT
from harness.agent.body import Body
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import Config, load_config, with_overrides
from harness.malmo.backends import mock_args, mock_servers


def free(cfg: Config, ms_per_tick: int, jitter: float) -> Config:
    return with_overrides(cfg, mission={"ms_per_tick": ms_per_tick},
                          backend={"mock_clock": "free", "mock_tick_jitter": jitter})


def oracle_found(world: World, cfg: Config, map_name: str, seed: int, items) -> list[bool]:
    """Each item's one-location plan run on a mock with ``cfg``'s clock: was the item found?"""
    found = []
    with mock_servers(1, extra_args=mock_args(cfg.backend)) as (address,):
        nav = navigator(world, cfg)
        build = mission_factory(world, cfg, map_name=map_name, seed=seed, summary="free clock benchmark")
        for p in items:
            with client_for(address, cfg) as client:
                r = run_plan(client, world, nav, map_name=map_name, plan=[PlanVisit(p.location, (p.name,))],
                             start=mission_xml.agent_start(world, seed), mission_for=build,
                             route_mode=cfg.agent.route, search_ticks=search_ticks(cfg),
                             identification=cfg.agent.identification)
            found.append(r.success)
    return found


def walk_across(world: World, cfg: Config, start_name: str, end_name: str) -> str:
    start, end = world.town.location(start_name).entrance, world.town.location(end_name).entrance
    with mock_servers(1, extra_args=mock_args(cfg.backend)) as (address,):
        nav = navigator(world, cfg)
        build = mission_factory(world, cfg, map_name="high", seed=0, summary="free clock benchmark")
        with client_for(address, cfg) as client:
            body = Body(client, client.start_mission(build(nav.safe_point(*start))))
            t0 = time.perf_counter()
            leg = nav.walk_to(body, end)
            wall = time.perf_counter() - t0
    s = body.stats
    return (f"{leg.outcome}: {s.ticks} ticks ({s.ticks / 20:.1f} s game time), {wall:.1f} s wall "
            f"({s.ticks / 20 / wall:.1f}x real time), {s.steps} steps, path {s.path_blocks:.0f} blocks")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "demo.yaml")
    ap.add_argument("--map", default="low", choices=("low", "medium", "high"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--items", type=int, default=30, help="placed items to run oracle plans for (a seeded sample)")
    ap.add_argument("--motion", default="continuous", choices=("continuous", "teleport"))
    ap.add_argument("--ms-per-tick", type=int, default=5, help="MsPerTick of the free-clock runs")
    ap.add_argument("--jitter", type=float, default=0.2, help="the free clock's tick jitter")
    ap.add_argument("--across", default="farm,garden", help="the walk across the town: FROM,TO locations")
    ap.add_argument("--skip-walks", action="store_true")
    ap.add_argument("--skip-agreement", action="store_true")
    args = ap.parse_args()

    base = with_overrides(load_config(args.config), agent={"motion": args.motion})
    world = load_world(base.clt_dir)
    if not args.skip_agreement:
        placed = [p for p in mission_xml.item_placements(world, args.map, args.seed, base.mission.placement)
                  if p.malmo_type != "air"]
        items = random.Random(args.seed).sample(placed, min(args.items, len(placed)))
        t0 = time.perf_counter()
        stepped = oracle_found(world, base, args.map, args.seed, items)
        t1 = time.perf_counter()
        print(f"stepped: {len(items)} oracle plan runs, {sum(stepped)} found, {t1 - t0:.0f} s wall", flush=True)
        freed = oracle_found(world, free(base, args.ms_per_tick, args.jitter), args.map, args.seed, items)
        t2 = time.perf_counter()
        for p, a, b in zip(items, stepped, freed):
            print(f"{p.location:>12} {p.name:<28} stepped {'found' if a else 'not found':<9}  "
                  f"free {'found' if b else 'not found':<9}{'' if a == b else '  DIFFERS'}")
        same = sum(a == b for a, b in zip(stepped, freed))
        print(f"agreement stepped vs free (MsPerTick {args.ms_per_tick}, jitter {args.jitter:g}, {args.motion}): "
              f"{same}/{len(items)} = {100 * same / len(items):.1f} %; found stepped {sum(stepped)}, "
              f"free {sum(freed)}; wall {t1 - t0:.0f} s stepped, {t2 - t1:.0f} s free")
    if not args.skip_walks:
        a, b = args.across.split(",")
        for ms in (50, 5):
            print(f"walk {a} -> {b}, free clock, MsPerTick {ms}: {walk_across(world, free(base, ms, 0.0), a, b)}")


if __name__ == "__main__":
    main()
