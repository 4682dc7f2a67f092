"""The construal methods' parameters: per-level thresholds and hops, and the authors' quirks."""

from __future__ import annotations

from dataclasses import dataclass, fields

from harness.config import ConstrualConfig
from harness.registry import CONSTRUAL_METHODS

#: Slack for "within the threshold": the cosine distance of two equal vectors computed in
#: floating point may come out a few ulps above 0, and must still count as within 0.
WITHIN_TOLERANCE = 1e-9


@dataclass(frozen=True)
class ConstrualParams(ConstrualConfig):
    """Everything a construal method needs besides beliefs, facts and knowledge: the config
    section's fields (documented on :class:`harness.config.ConstrualConfig`) and helpers."""

    @classmethod
    def from_config(cls, config: ConstrualConfig) -> ConstrualParams:
        return cls(**{f.name: getattr(config, f.name) for f in fields(config)})

    @classmethod
    def authors(cls) -> ConstrualParams:
        """Every quirk of the authors' published code switched on."""
        return cls(direct_uses_facts=False, direct_cumulative=False, similarity_upper_triangle=True,
                   similarity_decimals=3, clustering_strict_join=True, clustering_keeps_beliefs=False)

    def levels(self, method: str) -> int:
        """How many construal levels ``method`` (a registered one) has."""
        return CONSTRUAL_METHODS.get(method).levels(self)


def level_value(values: tuple, level: int, what: str):
    """``values[level]`` with an error that names the method's levels."""
    if not 0 <= level < len(values):
        raise ValueError(f"{what}: level {level} is out of range; this configuration has levels "
                         f"0..{len(values) - 1} ({', '.join(map(str, values))})")
    return values[level]
