"""Command-line values the subcommands share, with errors that name the flag and the value."""

from __future__ import annotations

import argparse
import math

from harness.config import Config, ConfigError, load_config, with_overrides


def point(text: str, flag: str) -> tuple[float, float]:
    """``X,Z`` as two finite numbers (write ``--flag=-5,700`` for a negative x)."""
    try:
        x, z = (float(p) for p in text.split(","))
    except ValueError:
        raise ConfigError(f"{flag}: {text!r} should be X,Z (two numbers, e.g. 42.5,700)") from None
    if not (math.isfinite(x) and math.isfinite(z)):
        raise ConfigError(f"{flag}: {text!r} should be two finite numbers")
    return (x, z)


def checked_task(task: str, world, flag: str = "--task") -> str:
    """A truth.xlsx display name; otherwise an error suggesting the nearest names."""
    import difflib

    if task in world.items:
        return task
    folded = {name.lower(): name for name in world.items}
    if task.lower() in folded:
        return folded[task.lower()]
    close = difflib.get_close_matches(task, list(world.items), n=3)
    hint = f" (did you mean {', '.join(repr(c) for c in close)}?)" if close else ""
    raise ConfigError(f"{flag}: {task!r} is not an item of truth.xlsx{hint}")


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
        cfg = with_overrides(cfg, agent={"motion": args.motion})
    return cfg
