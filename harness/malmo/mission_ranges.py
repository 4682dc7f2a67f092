"""The observation ranges a mission asks Malmo for, read from its XML.

A Malmo agent is given its mission's XML, and what it sees is what that mission's producers
report: the blocks of each ObservationFromGrid ``Grid`` (corners relative to the agent's floored
feet) and the entities of each ObservationFromNearbyEntities ``Range`` (half-widths). The agent
takes the extents it works with from here, never from the generator's constants, so it reads a
mission built by any generator the way Malmo serves it; a range the agent needs and the mission
lacks is a :class:`MissingRange` naming it.
"""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from clt_world.mission_terms import MALMO_NS

Corner = tuple[int, int, int]

_GRID, _RANGE = f"{{{MALMO_NS}}}Grid", f"{{{MALMO_NS}}}Range"


class MissingRange(LookupError):
    """The mission has no observation range of a name the agent needs, or one it cannot use."""


@dataclass(frozen=True)
class MissionRanges:
    """A mission's grids (name -> (min corner, max corner)) and entity ranges (name -> half-widths)."""
    grids: dict[str, tuple[Corner, Corner]]
    entities: dict[str, tuple[float, float, float]]

    def grid(self, name: str, needed_for: str = "the agent") -> tuple[Corner, Corner]:
        """The (min, max) corners of the mission's ``Grid`` ``name``."""
        try:
            return self.grids[name]
        except KeyError:
            raise MissingRange(f"the mission has no ObservationFromGrid Grid name={name!r}, which {needed_for} "
                               f"reads (its grids: {', '.join(self.grids) or 'none'})") from None

    def entity_range(self, name: str, needed_for: str = "the agent") -> tuple[float, float, float]:
        """The (x, y, z) half-widths of the mission's NearbyEntities ``Range`` ``name``."""
        try:
            return self.entities[name]
        except KeyError:
            raise MissingRange(f"the mission has no ObservationFromNearbyEntities Range name={name!r}, which "
                               f"{needed_for} reads (its ranges: {', '.join(self.entities) or 'none'})") from None


def _corner(grid: etree._Element, which: str) -> Corner:
    name = grid.get("name")
    el = grid.find(f"{{{MALMO_NS}}}{which}")
    if el is None:
        raise MissingRange(f"the mission's Grid name={name!r} has no <{which}> corner")
    try:
        return tuple(int(el.get(axis, "")) for axis in "xyz")     # type: ignore[return-value]
    except ValueError:
        raise MissingRange(f"the mission's Grid name={name!r}: <{which}> {dict(el.attrib)} should give "
                           "whole-number x, y and z") from None


def _half_widths(r: etree._Element) -> tuple[float, float, float]:
    try:
        return tuple(float(r.get(f"{axis}range", "")) for axis in "xyz")   # type: ignore[return-value]
    except ValueError:
        raise MissingRange(f"the mission's Range name={r.get('name')!r}: {dict(r.attrib)} should give numeric "
                           "xrange, yrange and zrange") from None


def mission_ranges(mission: etree._Element) -> MissionRanges:
    """Every named Grid and Range of a ``<Mission>`` element."""
    grids = {g.get("name"): (_corner(g, "min"), _corner(g, "max")) for g in mission.iter(_GRID)}
    entities = {r.get("name"): _half_widths(r) for r in mission.iter(_RANGE)}
    return MissionRanges(grids, entities)
