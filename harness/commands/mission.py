"""``clt mission ...``: write one plan run's Malmo mission XML, or validate any mission file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.commands.arguments import add_registered, add_set_option, registered, say_if_moved, town_point
from harness.config import Config, ConfigError, load_config, unknown_item, with_set
from harness.registry import MAPS, MOTIONS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("mission", help="write one Malmo mission XML (or validate one)",
                       description="Write the mission XML of one plan run: the town, the items placed with the "
                                   "trial's seed, the agent. With --validate, check any file against Mission.xsd.")
    p.add_argument("--config", type=Path, help="experiment config (default: the built-in defaults)")
    add_registered(p, "--map", MAPS, "the map complexity")
    p.add_argument("--task", help="the trial's task item (a truth.xlsx id_item), recorded in About/Summary")
    p.add_argument("--seed", help="the trial seed (integer)")
    p.add_argument("--plan", help="the plan run within the trial (integer, recorded in About/Summary)")
    p.add_argument("--at", metavar="X,Z", help="agent start inside the town, moved to the nearest free maze cell "
                                                "if need be (default: the trial's first start for --seed; write "
                                                "--at=-5,700 for a negative x)")
    add_set_option(p)
    p.add_argument("-o", "--output", type=Path, help="write here instead of stdout")
    p.add_argument("--validate", type=Path, metavar="FILE", help="validate FILE against Mission.xsd and exit")
    p.add_argument("--census", action="store_true",
                   help="run the mission's world for its first ticks (on a mock server it starts, or --backend "
                        "malmo) and print, per location, the items drawn, seen from the ground, moved, hidden on "
                        "blocks and removed, the blocks drawn and left, the floating blocks, and the types seen")
    p.add_argument("--backend", choices=("mock", "malmo"), default="mock",
                   help="where --census runs the world (default: a mock server it starts; malmo: backend.malmo)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.validate:
        return _validate(args.validate)
    from clt_world import load_world
    from mission_xml import build_mission, mission_summary
    from mission_xml.agent_start import start_position

    cfg = load_config(args.config, args.overrides) if args.config else with_set(Config(), args.overrides)
    map_name = _required(args.map, "--map")
    registered(MAPS, map_name, "--map")
    seed = _integer(_required(args.seed, "--seed"), "--seed")
    plan = None if args.plan is None else _integer(args.plan, "--plan")
    task = _required(args.task, "--task")
    world = load_world(cfg.clt_dir, cfg.data.verify_checksums)
    problem = unknown_item(task, world.items)
    if problem:
        raise ConfigError(f"--task: {problem}")
    agent_at = None
    if args.at is not None:
        given = town_point(world, args.at, "--at")
        agent_at = start_position(world, given)
        say_if_moved("--at", given, agent_at)
    try:
        xml = build_mission(world, cfg.mission, map_name=map_name, seed=seed, agent_at=agent_at,
                            summary=mission_summary(task, map_name, seed, plan),
                            look_around=MOTIONS.get(cfg.agent.motion).looks_around)
    except ConfigError as exc:  # a mission.* value of the config
        raise ConfigError(f"{cfg.source}: {exc}") from None
    if args.census:
        _print_census(xml, world, cfg, map_name, seed, args.backend)
        if args.output is None:
            return 0
    if args.output is None:
        sys.stdout.write(xml)
        return 0
    try:
        args.output.write_text(xml, encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"-o: cannot write {str(args.output)!r}: {exc.strerror}") from None
    print(f"wrote {args.output} ({len(xml.encode('utf-8'))} bytes)", file=sys.stderr)
    return 0


def _print_census(xml: str, world, cfg: Config, map_name: str, seed: int, backend: str) -> None:
    from harness.config import with_overrides
    from harness.experiment.census import census_lines, census_service, take_census

    with census_service(with_overrides(cfg, backend={"kind": backend}).backend) as (host, port):
        census = take_census(xml, world.town, map_name, host, port)
    print(f"census of the {map_name} map, seed {seed} (placement {cfg.mission.placement}, terrain "
          f"{cfg.mission.terrain or 'default'}, {cfg.mission.world} world), after its first ticks on {backend}:")
    for line in census_lines(census):
        print(line)
    if cfg.mission.placement == "authors_exact":
        from mission_xml.authors_placement import their_draws

        for d in their_draws(world, map_name, seed):
            if d.rejected:
                print(f"not drawn: their {d.first.draw} {d.first.malmo_type} ({d.first.name}, at {d.x}, {d.y}, {d.z} "
                      f"in the {d.location}): Malmo's schema refuses the type, and would refuse the mission")


def _validate(path: Path) -> int:
    from mission_xml import MissionInvalid, validate_mission
    from mission_xml.validate import mission_schema_file

    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(f"--validate: cannot read {str(path)!r}: {exc.strerror}") from None
    schema = mission_schema_file()
    try:
        validate_mission(data)
    except MissionInvalid as exc:
        raise MissionInvalid(f"{path}: {exc}") from None
    print(f"{path}: valid Malmo mission (judged by {schema})")
    return 0


def _required(value: str | None, flag: str) -> str:
    if value is None:
        raise ConfigError(f"{flag} is required to write a mission (or use --validate FILE)")
    return value


def _integer(text: str, flag: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise ConfigError(f"{flag}: {text!r} is not an integer") from None
