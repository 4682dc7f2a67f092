"""``clt map``: draw a mission, seen from above, with the map's locations labelled.

The same program is ``python -m harness.commands.map``; both report bad input the one
way every command does (:mod:`harness.commands.errors`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from harness.registry import MAPS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("map", help="draw a mission seen from above into a PNG (generated, or --xml FILE)",
                       description="Draw what a mission's XML builds, seen from above, with the locations of "
                                   "--map labelled: a generated mission (--seed, --config), or any mission file.")
    add_arguments(p)
    p.set_defaults(func=run)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--map", default=MAPS.builtins()[-1], choices=MAPS.names(),
                   help="map complexity (default: the most complex built-in one)")
    p.add_argument("--seed", type=int, default=0, help="the trial seed of the generated mission (default 0)")
    p.add_argument("--config", type=Path, help="config whose mission section to use (default: built-in)")
    p.add_argument("--xml", type=Path, metavar="FILE", help="draw this Malmo mission file instead of generating one")
    p.add_argument("-o", "--output", type=Path, help="PNG path (default out/mission_map_<map>.png)")
    p.add_argument("--no-census", dest="census", action="store_false",
                   help="do not run the world on a mock server to mark the items it hides on blocks or removes")


def run(args: argparse.Namespace) -> int:
    from clt_world import load_world
    from harness.commands.arguments import writable
    from harness.config import Config, ConfigError, load_config
    from harness.report.mission_map import render, top_view
    from mission_xml import MissionInvalid, build_mission, validate_mission

    cfg = load_config(args.config) if args.config else Config()
    out = args.output or Path("out") / f"mission_map_{args.map}.png"
    writable(out, "-o")
    world = load_world(cfg.clt_dir, cfg.data.verify_checksums)
    if args.xml:
        try:
            xml = args.xml.read_bytes()
        except OSError as exc:
            raise ConfigError(f"--xml: cannot read {str(args.xml)!r}: {exc.strerror}") from None
        try:
            validate_mission(xml)
        except MissionInvalid as exc:
            raise MissionInvalid(f"--xml {args.xml}: {exc}; --xml takes a Malmo mission file") from None
        source = str(args.xml)
    else:
        xml = build_mission(world, cfg.mission, map_name=args.map, seed=args.seed).encode("utf-8")
        source = f"{cfg.mission.world} world, seed {args.seed}"
    census = None
    if args.census:
        from harness.experiment.census import census_service, take_census

        with census_service() as (host, port):
            census = take_census(xml.decode("utf-8"), world.town, args.map, host, port)
    try:
        render(top_view(xml, world.town.extent), world.town.locations(args.map), out,
               f"Mission XML, {args.map} map ({source}), seen from above", census)
    except OSError as exc:
        raise ConfigError(f"-o: cannot write {str(out)!r}: {exc.strerror or exc}") from None
    print(out)
    return 0


def standalone(argv: list[str] | None = None) -> int:
    """``python -m harness.commands.map``: this command on its own."""
    from harness.commands.errors import OneLineParser, add_log_level, run_main
    from harness.report import mission_map

    parser = OneLineParser(prog="python -m harness.commands.map", description=mission_map.__doc__.splitlines()[0])
    add_arguments(parser)
    add_log_level(parser)
    return run_main("mission_map", parser, argv, run)


if __name__ == "__main__":
    raise SystemExit(standalone())
