"""Searching one location for the items a plan expects there.

The authors' pattern: walk to the entrance, then the middle, then points near the north, east,
south and west edges (5 blocks in), observing all the while. The search for an item stops once it
is seen there; the location is done once all its items are. Searching has a game-time budget
(60 s by default) counted from the entrance. An item looked for and not seen when the pattern is
complete, or when the budget is spent, is a failed search.
"""

from __future__ import annotations

from dataclasses import dataclass

from harness.agent.body import Body
from harness.agent.navigation import Navigator
from harness.agent.sightings import SightingLog
from harness.world.town import Location


@dataclass(frozen=True)
class SearchResult:
    location: str
    found: tuple[str, ...]
    not_found: tuple[str, ...]
    points_visited: tuple[str, ...]
    ticks: int
    reason: str        # all_found | pattern_done | time_up
    #: sought items the agent observed the location without seeing, before it first saw them there
    #: (or at all): the authors' per-observation failed searches
    missed_on_arrival: tuple[str, ...] = ()

    @property
    def success(self) -> bool:
        return not self.not_found


def search_location(nav: Navigator, body: Body, log: SightingLog, location: Location,
                    items: tuple[str, ...], search_ticks: int, edge_offset: float = 5.0) -> SearchResult:
    def all_found() -> bool:
        return all(log.has_seen(item, location.name) for item in items)

    start = body.ticks
    since = log.observations
    visited: list[str] = []
    reason = "pattern_done"
    points = location.search_points(edge_offset)
    nav.walk_to(body, points[0][1], stop_when=all_found)   # the entrance: its own leg budget
    visited.append(points[0][0])
    searching_since = body.ticks
    for label, point in points[1:]:
        if all_found():
            break
        remaining = search_ticks - (body.ticks - searching_since)
        if remaining <= 0:
            reason = "time_up"
            break
        nav.walk_to(body, point, stop_when=all_found, max_ticks=remaining)
        visited.append(label)
    if all_found():
        reason = "all_found"
    elif body.ticks - searching_since >= search_ticks:
        reason = "time_up"
    found = tuple(i for i in items if log.has_seen(i, location.name))
    missed = tuple(i for i in items if log.missed_on_arrival(i, location.name, since))
    return SearchResult(location.name, found, tuple(i for i in items if i not in found), tuple(visited),
                        body.ticks - start, reason, missed)
