"""The nine exit markers (``clt_world/data/exit_markers.yaml``): where each plan run's mission ends."""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

from clt_world import DataError
from clt_world.files import load_data

EXITS_FILE = "exit_markers.yaml"


class ExitMarker(NamedTuple):
    x: float
    y: float
    z: float
    tolerance: float


@lru_cache(maxsize=1)
def exit_markers() -> tuple[ExitMarker, ...]:
    """The authors' exits, for ``AgentQuitFromReachingPosition`` and the agent's walk out."""
    data, path = load_data(EXITS_FILE, ("points", "y", "tolerance"))
    out = []
    for i, point in enumerate(data["points"] or ()):
        if not (isinstance(point, list) and len(point) == 2 and all(isinstance(v, (int, float)) for v in point)):
            raise DataError(f"{path}: points[{i}]: {point!r} should be [x, z]")
        out.append(ExitMarker(point[0], data["y"], point[1], data["tolerance"]))
    if not out:
        raise DataError(f"{path}: lists no exit")
    return tuple(out)
