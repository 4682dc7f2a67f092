"""Command-line values the subcommands share, with errors that name the flag and the value."""

from __future__ import annotations

import argparse
import logging
import math
import os
from pathlib import Path

from clt_world import Location, World
from clt_world.town import NotOnMap
from harness.config import Config, ConfigError, load_config, with_overrides
from harness.registry import MOTIONS, Registry

log = logging.getLogger("harness.commands")


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1 (argparse's error names the flag)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be at least 1")
    return value


def point(text: str, flag: str) -> tuple[float, float]:
    """``X,Z`` as two finite numbers (write ``--flag=-5,700`` for a negative x)."""
    try:
        x, z = (float(p) for p in text.split(","))
    except ValueError:
        raise ConfigError(f"{flag}: {text!r} should be X,Z (two numbers, e.g. 42.5,700)") from None
    if not (math.isfinite(x) and math.isfinite(z)):
        raise ConfigError(f"{flag}: {text!r} should be two finite numbers")
    return (x, z)


def town_point(world: World, text: str, flag: str) -> tuple[float, float]:
    """``X,Z`` inside the town's extent (map.xlsx's ``map`` row); outside it is refused, not moved."""
    x, z = point(text, flag)
    e = world.town.extent
    if not e.contains(x, z):
        raise ConfigError(f"{flag}: {text!r} is outside the town (x {e.xmin:g}..{e.xmax:g}, "
                          f"z {e.zmin:g}..{e.zmax:g}); give a point inside it")
    return (x, z)


def say_if_moved(flag: str, given: tuple[float, float], used: tuple[float, float]) -> None:
    """Log plainly that a given point was moved (to a free maze cell), and by how much."""
    moved = math.dist(given, used)
    if moved > 1e-9:
        log.warning("%s: (%g, %g) is not a free maze cell; moved %.2f blocks to (%.2f, %.2f)",
                    flag, *given, moved, *used)


def writable(path: Path, flag: str) -> None:
    """Refuse an output path whose folder cannot be made or written, before any work is done (the
    folder is made)."""
    blocking = next((p for p in path.parents if p.exists() and not p.is_dir()), None)
    if blocking is not None:
        raise ConfigError(f"{flag}: cannot write {str(path)!r}: {str(blocking)!r} is a file, not a directory")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{flag}: cannot write {str(path)!r}: {exc.strerror or exc}") from None
    if path.is_dir() or not os.access(path.parent, os.W_OK):
        why = "it is a directory" if path.is_dir() else "its folder is not writable"
        raise ConfigError(f"{flag}: cannot write {str(path)!r}: {why}")


def location_on(world: World, map_name: str, name: str, flag: str) -> Location:
    """The location ``name`` on the chosen map, else a :class:`ConfigError` naming the flag."""
    try:
        return world.town.location_on(map_name, name)
    except NotOnMap as exc:
        raise ConfigError(f"{flag}: {exc}") from None


def checked_task(task: str, world: World, flag: str = "--task") -> str:
    """A truth.xlsx display name, else an error naming the flag and the nearest name."""
    from harness.config import unknown_item

    problem = unknown_item(task, list(world.items))
    if problem is not None:
        raise ConfigError(f"{flag}: {problem}")
    return task


class _Registered:
    """The names of a registry, read only when a help text is printed (the built-in entries
    import their modules; a plain ``--help`` need not)."""

    def __init__(self, registry: Registry):
        self.registry = registry

    def __str__(self) -> str:
        return ", ".join(self.registry.names())


def add_registered(parser: argparse.ArgumentParser, flag: str, registry: Registry, help: str,
                   **kwargs) -> argparse.Action:
    """A flag naming an entry of ``registry``. It is checked (:func:`registered`) once the config
    is read, as its ``plugins`` may register the name; the help lists the registered ones."""
    action = parser.add_argument(flag, metavar="NAME", help=f"{help}: a registered {registry.kind} "
                                                            "(%(registered)s; a config's plugins register more)",
                                 **kwargs)
    action.registered = _Registered(registry)      # type: ignore[attr-defined]
    return action


def registered(registry: Registry, name: str, flag: str) -> str:
    """``name`` when ``registry`` has it (after the config's plugins are imported), else an error
    naming the flag, the value and the registered names."""
    if name not in registry:
        raise ConfigError(f"{flag}: {registry.unknown(name)}")
    return name


def add_game_options(parser: argparse.ArgumentParser) -> None:
    """``--backend`` and ``--motion``, which :func:`configured` applies over the config."""
    parser.add_argument("--backend", choices=("mock", "malmo"), help="override backend.kind")
    add_registered(parser, "--motion", MOTIONS, "override agent.motion")


def add_set_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override any config key, checked like the file (e.g. --set trial.max_plans=10); "
                             "repeatable")


def configured(args: argparse.Namespace) -> Config:
    """The config of ``--config`` with ``--set`` overrides, then ``--backend`` and ``--motion``."""
    cfg = load_config(args.config, getattr(args, "overrides", ()))
    if getattr(args, "backend", None):
        cfg = with_overrides(cfg, backend={"kind": args.backend})
    if getattr(args, "motion", None):
        cfg = with_overrides(cfg, agent={"motion": registered(MOTIONS, args.motion, "--motion")})
    return cfg
