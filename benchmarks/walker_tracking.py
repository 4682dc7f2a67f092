"""How closely the walker tracks its route: cross-track error on straight legs, in continuous motion.

Walks ``--legs`` legs between location entrances of a map (a fixed sample by ``--seed``), each in a
mission of its own on one mock server, with the paper config. For every observation the distance
from the body to the straight piece of the route it is on is taken, on pieces at least
``--min-piece`` blocks long and away from their ends (``--end-margin`` blocks, where the walker
turns for the next piece); prints the mean, median, 95th percentile and largest of those
distances, and the share of observations more than 0.1, 0.25 and 0.5 blocks off.

    python benchmarks/walker_tracking.py [--map high] [--legs 12] [--seed 0]
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
from pathlib import Path

from clt_world import load_world
from harness import PROJECT_ROOT
from harness.agent.body import Body
from harness.agent.session import client_for, mission_factory, navigator
from harness.config import load_config, with_overrides
from harness.malmo.backends import MockServer


def off_track(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    """(distance from p to the line through a and b, how far along a->b its foot lies)."""
    dx, dz = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dz)
    along = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / length
    return abs((p[0] - a[0]) * dz - (p[1] - a[1]) * dx) / length, along


def segment_distance(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    dx, dz = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / (dx * dx + dz * dz)))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dz)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=PROJECT_ROOT / "configs" / "paper.yaml")
    ap.add_argument("--map", default="high")
    ap.add_argument("--legs", type=int, default=12)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--min-piece", type=float, default=4.0)
    ap.add_argument("--end-margin", type=float, default=2.0)
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args()

    cfg = with_overrides(load_config(args.config, args.overrides), backend={"kind": "mock"},
                         agent={"motion": "continuous"})
    world = load_world(cfg.clt_dir)
    rng = random.Random(args.seed)
    locations = world.town.locations(args.map)
    pairs = [tuple(rng.sample(locations, 2)) for _ in range(args.legs)]
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name=args.map, seed=args.seed, summary="walker tracking")
    errors: list[float] = []
    server = MockServer()
    try:
        with client_for(server.address, cfg) as client:
            for a, b in pairs:
                start = nav.safe_point(*a.entrance)
                positions: list[tuple[float, float]] = []
                body = Body(client, client.start_mission(build(start)),
                            lambda o: positions.append((o.x, o.z)) if o.has_position else None)
                body.wait_for_position()
                route, _ok = nav.route(nav.block_map(body), body.position, b.entrance)
                points = [body.position, *route]
                leg = nav.walk_to(body, b.entrance)
                pieces = [(p, q) for p, q in zip(points, points[1:]) if math.dist(p, q) > 1e-6]
                for pos in positions:      # the piece the body is on: the nearest segment
                    d, along, length = min((segment_distance(pos, p, q),) + off_track(pos, p, q)[1:]
                                           + (math.dist(p, q),) for p, q in pieces)
                    if length >= args.min_piece and args.end_margin <= along <= length - args.end_margin:
                        errors.append(d)
                long = sum(math.dist(p, q) >= args.min_piece for p, q in pieces)
                print(f"{a.name} -> {b.name}: {leg.outcome}, {long} straight pieces", flush=True)
    finally:
        server.stop()
    if not errors:
        print("no observation on a straight piece")
        return
    errors.sort()
    n = len(errors)
    print(f"\ncross-track error over {n} observations on straight pieces ({args.map} map, {args.legs} legs): "
          f"mean {statistics.mean(errors):.3f}, median {statistics.median(errors):.3f}, "
          f"p95 {errors[int(0.95 * (n - 1))]:.3f}, max {errors[-1]:.3f} blocks; "
          + ", ".join(f"> {t} block: {100 * sum(e > t for e in errors) / n:.1f} %" for t in (0.1, 0.25, 0.5)))


if __name__ == "__main__":
    main()
