"""How often the authors' location lookup (their get_loc) files a sighting elsewhere than ours.

    python benchmarks/location_lookup.py [--tasks T ...] [--maps M ...] [--seeds S ...] [--construal C]

1. A census of the town: per map, the ground (in square blocks, on a quarter-block grid) where
   the two lookups differ: where ours finds a map location and theirs another (overlapping
   margins, the last of all 18 winning), and where ours finds none and theirs one off the map.
2. Trials (configs/paper.yaml on the mock, teleport motion) under the authors' lookup: along the
   very observations each trial makes, the distinct (item, location) sightings one lookup files
   and the other does not (those of theirs off the map apart); then each trial's row under
   either lookup.
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np

from clt_world import MAP_SETS, World, load_world
from harness import PROJECT_ROOT
from harness.agent import plan_run
from harness.agent.session import client_for
from harness.agent.sightings import SightingLog
from harness.config import load_config, with_set
from harness.experiment.trial import MapContext, TrialSpec, run_trial
from harness.malmo.backends import MockServer

STEP = 0.25


def filed(world: World, locations, x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Index (in map.xlsx order) of the location each point is filed under, -1 for none; last wins."""
    names = [loc.name for loc in world.town.all_locations]
    out = np.full(x.shape, -1)
    for loc in locations:
        r = loc.rect
        inside = (x >= r.xmin - 3) & (x <= r.xmax + 3) & (z >= r.zmin - 3) & (z <= r.zmax + 3)
        out[inside] = names.index(loc.name)
    return out


def census(world: World) -> None:
    e = world.town.extent
    x, z = np.meshgrid(np.arange(e.xmin, e.xmax, STEP) + STEP / 2, np.arange(e.zmin, e.zmax, STEP) + STEP / 2)
    names = [loc.name for loc in world.town.all_locations]
    theirs = filed(world, world.town.all_locations, np.round(x), np.round(z))
    print("ground where the lookups differ (square blocks):")
    for map_name in MAP_SETS:
        ours = filed(world, world.town.locations(map_name), x, z)
        on_map = ours >= 0
        differ = ours != theirs
        moved = Counter()
        for a, b in zip(ours[differ & on_map], theirs[differ & on_map]):
            moved[(names[a], "none" if b < 0 else names[b])] += 1
        off = Counter(names[b] for b in theirs[differ & ~on_map] if b >= 0)
        area = STEP * STEP
        print(f"  {map_name}: located by ours {on_map.sum() * area:.0f}; refiled by theirs "
              f"{(differ & on_map).sum() * area:.0f}; off the map, located only by theirs "
              f"{(differ & ~on_map).sum() * area:.0f}")
        for (a, b), n in moved.most_common():
            print(f"    {a} -> {b}: {n * area:.0f}")
        if off:
            print("    none -> " + ", ".join(f"{b} {n * area:.0f}" for b, n in off.most_common()))


class TalliedLog(SightingLog):
    """A sighting log that also files every observation by our lookup, to compare the pairs."""
    runs: list[TalliedLog] = []     # the logs of the trial under way

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.ours: set[tuple[str, str]] = set()
        TalliedLog.runs.append(self)

    def __call__(self, obs) -> None:
        super().__call__(obs)
        if obs.has_position:
            ours = self.town.location_at(obs.x, obs.z, self.map_name, self.margin)
            if ours is not None:
                self.ours.update((n, ours.name) for n in self.names_in(obs))


def trials(args) -> None:
    base = with_set(load_config(PROJECT_ROOT / "configs" / "paper.yaml"),
                    ["backend.kind=mock", "agent.motion=teleport"])
    world = load_world(base.clt_dir)
    server = MockServer()
    plan_run.SightingLog = TalliedLog
    print("trials (paper.yaml, mock, teleport), along the authors' lookup's observations:")
    print(f"  {'trial':<32} {'pairs':>6} {'only theirs':>11} {'off map':>7} {'only ours':>9}   "
          f"row under map -> authors (result, runs, observations, distance_cm)")
    try:
        for map_name in args.maps:
            rows = {}
            for lookup in ("map", "authors"):
                cfg = with_set(base, [f"agent.location_lookup={lookup}"])
                ctx = MapContext.build(cfg, world, map_name)
                for task in args.tasks:
                    for seed in args.seeds:
                        TalliedLog.runs = []
                        with client_for(server.address, cfg) as client:
                            out = run_trial(ctx, TrialSpec(task, args.construal, map_name, seed), client)
                        theirs = set().union(*(set(log.pairs()) for log in TalliedLog.runs))
                        ours = set().union(*(log.ours for log in TalliedLog.runs))
                        rows[lookup, task, seed] = (out, theirs - ours, ours - theirs)
            on_map = {loc.name for loc in world.town.locations(map_name)}
            for task in args.tasks:
                for seed in args.seeds:
                    (a, _, _), (b, theirs, ours) = rows["map", task, seed], rows["authors", task, seed]
                    seen = set().union(*(r.sightings for r in b.results))
                    off = {p for p in theirs if p[1] not in on_map}
                    cell = lambda r: f"{r.result} {r.plan_runs} {r.observations} {r.distance_cm}"
                    print(f"  {f'{task}/{map_name}/{seed}':<32} {len(seen):>6} {len(theirs):>11} {len(off):>7} "
                          f"{len(ours):>9}   {cell(a.row)} -> {cell(b.row)}")
    finally:
        server.stop()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", nargs="+", default=["cake", "dark oak boat", "oak sign"])
    ap.add_argument("--maps", nargs="+", default=list(MAP_SETS))
    ap.add_argument("--seeds", nargs="+", type=int, default=[0])
    ap.add_argument("--construal", default="similarity")
    ap.add_argument("--census-only", action="store_true")
    args = ap.parse_args()
    census(load_world(load_config(PROJECT_ROOT / "configs" / "paper.yaml").clt_dir))
    if not args.census_only:
        trials(args)


if __name__ == "__main__":
    main()
