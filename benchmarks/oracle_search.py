"""Oracle plan runs: a one-location plan to where the mission really put an item, in both motion modes.

For each map, ``--items`` drawn items (a fixed sample by ``--seed``) are looked for one after the
other, each in its own plan run that starts where the last one ended, on one mock server, with
the paper config (backend mock). Prints per mode how many were found, how often the two modes
agree item by item, wall milliseconds per plan run, and how a plan run's time splits: building
the mission, starting it on the mock, walking and searching, and the walk to the exit. Wall time
depends on what else the machine runs; the CPU time the agent and the mock spent per plan run is
printed beside it (the mock's from /proc, in 10 ms clock ticks summed over the runs). The mock
validates each mission against Malmo's schemas when ``MALMO_XSD_PATH`` is set, as ``make``
sets it (``make bench`` runs this with it).

    python benchmarks/oracle_search.py [--items 40] [--seed 0] [--maps low medium high]
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import mission_xml
from clt_world import load_world
from harness import PROJECT_ROOT
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import load_config, with_overrides
from harness.malmo.backends import MockServer

MODES = ("continuous", "teleport")
PHASES = ("build", "start", "walk/search", "exit")


@dataclass
class Phases:
    """Wall seconds per phase of the plan runs of one mode, marked by wrapping the run's parts."""
    totals: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    mark: float = 0.0
    phase: str = ""

    def enter(self, phase: str) -> None:
        now = time.perf_counter()
        if self.phase:
            self.totals[self.phase] += now - self.mark
        self.phase, self.mark = phase, now


def instrument(phases: Phases, client, nav, build):
    """Wrap the mission builder, the client's start and the navigator's exit lookup so that the
    phases of a plan run can be timed without changing ``run_plan``."""
    start_mission, nearest_exit = client.start_mission, nav.nearest_exit

    def timed_build(at):
        phases.enter("build")
        return build(at)

    def timed_start(xml):
        phases.enter("start")
        obs = start_mission(xml)
        phases.enter("walk/search")
        return obs

    def timed_exit(x, z):
        phases.enter("exit")
        return nearest_exit(x, z)

    client.start_mission, nav.nearest_exit = timed_start, timed_exit
    return timed_build


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of a process (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def sample(world, cfg, map_name: str, trial_seed: int, n: int, rng: random.Random):
    placed = [p for p in mission_xml.item_placements(world, map_name, trial_seed, cfg.mission.placement)
              if p.malmo_type != "air"]
    return rng.sample(placed, min(n, len(placed)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "paper.yaml")
    ap.add_argument("--items", type=int, default=40, help="items per map")
    ap.add_argument("--seed", type=int, default=0, help="trial seed (item placement) and sample seed")
    ap.add_argument("--maps", nargs="+", default=["low", "medium", "high"])
    ap.add_argument("--spin-us", type=int, default=200, help="the mock's --spin-us (its default: 200)")
    ap.add_argument("--disagreements", action="store_true", help="list the items the two modes disagree on")
    args = ap.parse_args()

    base = with_overrides(load_config(args.config), backend={"kind": "mock"})
    world = load_world(base.clt_dir)
    found: dict[str, dict[tuple[str, int], bool]] = {m: {} for m in MODES}
    sampled: dict[tuple[str, int], object] = {}
    walls: dict[str, list[float]] = {m: [] for m in MODES}
    phases = {m: Phases() for m in MODES}
    ticks: dict[str, list[int]] = {m: [] for m in MODES}
    dist: dict[str, list[int]] = {m: [] for m in MODES}
    cpu: dict[str, float] = {m: 0.0 for m in MODES}
    steps: dict[str, int] = {m: 0 for m in MODES}
    server = MockServer(extra_args=["--spin-us", str(args.spin_us)])
    address, pid = server.address, server.process.pid
    try:
        for map_name in args.maps:
            items = sample(world, base, map_name, args.seed, args.items, random.Random(f"{args.seed}:{map_name}"))
            per_map = {}
            for motion in MODES:
                cfg = with_overrides(base, agent={"motion": motion})
                nav = navigator(world, cfg)
                with client_for(address, cfg) as client:
                    build = instrument(phases[motion], client, nav,
                                       mission_factory(world, cfg, map_name=map_name, seed=args.seed,
                                                       summary="oracle search"))
                    here = mission_xml.agent_start(world, args.seed)
                    hits = 0
                    for k, p in enumerate(items):
                        c0 = time.process_time() + cpu_seconds(pid)
                        t0 = time.perf_counter()
                        r = run_plan(client, world, nav, map_name=map_name,
                                     plan=[PlanVisit(p.location, (p.name,))], start=here, mission_for=build,
                                     route_mode=cfg.agent.route, search_ticks=search_ticks(cfg))
                        phases[motion].enter("")
                        walls[motion].append(time.perf_counter() - t0)
                        cpu[motion] += time.process_time() + cpu_seconds(pid) - c0
                        ok = r.found().get(p.name, False)
                        found[motion][(map_name, k)] = ok
                        sampled[(map_name, k)] = p
                        ticks[motion].append(r.ticks)
                        steps[motion] += r.steps
                        dist[motion].append(r.distance_cm)
                        hits += ok
                        here = r.end
                per_map[motion] = hits
            print(f"{map_name:<7} {len(items)} items: " +
                  ", ".join(f"{m} found {per_map[m]}" for m in MODES), flush=True)
    finally:
        server.stop()

    keys = list(found[MODES[0]])
    if args.disagreements:
        for key in keys:
            if found["continuous"][key] != found["teleport"][key]:
                p = sampled[key]
                print(f"disagree: {key[0]} {p.name!r} ({p.malmo_type}) at {p.location} ({p.x}, {p.y}, {p.z}): "
                      + ", ".join(f"{m} {'found' if found[m][key] else 'missed'}" for m in MODES))
    agree = sum(found["continuous"][k] == found["teleport"][k] for k in keys)
    print(f"\n{len(keys)} oracle plan runs per mode (paper config, backend mock, seed {args.seed})")
    print(f"{'mode':<11} {'found %':>8} {'ms/run':>8} {'median ms':>9} {'cpu ms':>7} {'steps':>6} "
          f"{'ticks/run':>9} {'cm/run':>8}  " + "  ".join(f"{ph + ' ms':>14}" for ph in PHASES))
    for m in MODES:
        n = len(walls[m])
        split = "  ".join(f"{phases[m].totals[ph] / n * 1e3:>14.1f}" for ph in PHASES)
        print(f"{m:<11} {100 * sum(found[m].values()) / n:>8.1f} {1e3 * sum(walls[m]) / n:>8.1f} "
              f"{1e3 * statistics.median(walls[m]):>9.1f} {1e3 * cpu[m] / n:>7.1f} {steps[m] / n:>6.0f} "
              f"{sum(ticks[m]) / n:>9.0f} {sum(dist[m]) / n:>8.0f}  {split}")
    c, t = sum(found["continuous"].values()), sum(found["teleport"].values())
    print(f"agreement item by item: {100 * agree / len(keys):.1f} %; continuous finds "
          f"{100 * c / max(t, 1):.1f} % as many as teleport; teleport is "
          f"{sum(walls['continuous']) / sum(walls['teleport']):.1f}x faster per plan run")


if __name__ == "__main__":
    main()
