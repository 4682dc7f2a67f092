"""Command-line values the subcommands share, with errors that name the flag and the value."""

from __future__ import annotations

import math

from harness.config import ConfigError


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
