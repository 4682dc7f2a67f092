"""``clt walk``: walk to one location in a real mission and print the controller's trace."""

from __future__ import annotations

import argparse
from pathlib import Path

from harness.commands.arguments import (add_game_options, add_registered, add_set_option, location_on, positive_int,
                                        registered, say_if_moved, town_point, writable)
from harness.commands.errors import EXIT_NOT_REACHED, EXIT_OK
from harness.registry import MAPS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("walk", help="walk to a location's entrance and print the trace (controller at work)")
    p.add_argument("--config", type=Path, required=True)
    add_registered(p, "--map", MAPS, "the map complexity", required=True)
    p.add_argument("--to", required=True, metavar="LOCATION", help="a location of --map, e.g. 'gas station'")
    p.add_argument("--from", dest="start", metavar="X,Z",
                   help="start inside the town, moved to the nearest free maze cell if need be (default: the "
                        "seed's start)")
    p.add_argument("--seed", type=int, default=0)
    add_game_options(p)
    p.add_argument("--png", type=Path, help="write a top-down picture of the path over the maze")
    add_set_option(p)
    p.add_argument("--every", type=positive_int, default=1, metavar="N", help="print every Nth step of the trace")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import mission_xml
    from clt_world import load_world
    from harness.agent.body import Body, MissionOver
    from harness.agent.session import client_for, mission_factory, navigator
    from harness.commands.arguments import configured
    from harness.config import ConfigError
    from harness.malmo.backends import services

    cfg = configured(args)
    registered(MAPS, args.map, "--map")
    if args.png:
        writable(args.png, "--png")      # before the walk, so that a typo costs no mission
    world = load_world(cfg.clt_dir, cfg.data.verify_checksums)
    location = location_on(world, args.map, args.to, "--to")
    nav = navigator(world, cfg)
    if args.start:
        given = town_point(world, args.start, "--from")
        start = nav.safe_point(*given)
        say_if_moved("--from", given, start)
    else:
        start = nav.safe_point(*mission_xml.agent_start(world, args.seed))
    build = mission_factory(world, cfg, map_name=args.map, seed=args.seed, summary=f"clt walk to {location.name}")

    mission = build(start)          # a mission the schema refuses is reported before any game starts
    with services(cfg.backend, 1) as (address,):
        client = client_for(address, cfg)
        with client:
            body = Body(client, client.start_mission(mission), keep_trace=True)
            try:
                body.wait_for_position()
                leg = nav.walk_to(body, location.entrance)
                outcome = leg.outcome
            except MissionOver:
                outcome = "mission over"
    trace = body.trace or []
    print(f"walk from ({start[0]:.2f}, {start[1]:.2f}) to {location.name} entrance {location.entrance} "
          f"on {address} ({cfg.backend.kind}, {cfg.agent.motion})")
    print(f"{'tick':>6} {'x':>8} {'z':>8} {'yaw':>8}  commands")
    for i, (tick, x, z, yaw, cmds) in enumerate(trace):
        if i % args.every == 0 and x is not None:
            print(f"{tick:6d} {x:8.2f} {z:8.2f} {yaw:8.1f}  {'; '.join(cmds)}")
    final = body.obs
    dist = ((final.x - location.entrance[0]) ** 2 + (final.z - location.entrance[1]) ** 2) ** 0.5
    print(f"outcome: {outcome}; {body.stats.ticks} ticks ({body.stats.ticks / 20:.1f} s game time), "
          f"{body.stats.steps} steps, DistanceTravelled {body.stats.distance_cm} cm, "
          f"path {body.stats.path_blocks:.1f} blocks, {dist:.2f} blocks from the entrance, "
          f"{body.stats.wall_s:.2f} s wall")
    if args.png:
        from harness.report.path_plot import plot_path

        waypoints = nav.waypoints(start, location.entrance)
        try:
            plot_path(world, [(x, z) for _, x, z, _, _ in trace if x is not None], waypoints, args.png,
                      title=f"walk to {location.name} ({cfg.agent.motion})", map_name=args.map)
        except OSError as exc:
            raise ConfigError(f"--png: cannot write {str(args.png)!r}: {exc.strerror or exc}") from None
        print(f"wrote {args.png}")
    return EXIT_OK if outcome == "reached" else EXIT_NOT_REACHED
