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
