"""Searching one location for the items a plan expects there.

The authors' pattern: walk to the entrance, then the middle, then points near the north, east,
south and west edges (5 blocks in), observing all the while. The search for an item stops once it
is seen there; the location is done once all its items are. Searching has a game-time budget
(60 s by default) counted from the entrance. An item looked for and not seen when the pattern is
complete, or when the budget is spent, is a failed search. A point the agent cannot reach on what
it knows of the blocks (its column and those around it blocked, or walled in) is listed as
unreachable, with a log line, and the search moves on to the next.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from clt_world.town import Location
from harness.agent.body import Body
from harness.agent.navigation import Navigator
from harness.agent.sightings import SightingLog

logger = logging.getLogger(__name__)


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
    unreachable: tuple[str, ...] = ()   # search points the agent could not get to

    @property
    def success(self) -> bool:
        return not self.not_found


def search_location(nav: Navigator, body: Body, log: SightingLog, location: Location,
                    items: tuple[str, ...], search_ticks: int, edge_offset: float = 5.0) -> SearchResult:
    found_at, found = -1, False     # the log's version when last worked out, and the answer then

    def all_found() -> bool:        # asked every tick; the answer changes only with a new sighting
        nonlocal found_at, found
        if found_at != log.version:
            found_at, found = log.version, all(log.has_seen(item, location.name) for item in items)
        return found

    start = body.ticks
    since = log.observations
    visited: list[str] = []
    reason = "pattern_done"
    points = location.search_points(edge_offset)
    unreachable: list[str] = []

    def leg(label: str, point: tuple[float, float], max_ticks: int | None = None) -> None:
        outcome = nav.walk_to(body, point, stop_when=all_found, max_ticks=max_ticks).outcome
        if outcome in ("unreachable", "stuck"):
            unreachable.append(label)
            logger.info("%s: the %s search point %s cannot be reached (%s); moving on",
                        location.name, label, point, outcome)
        else:
            visited.append(label)

    leg(*points[0])          # the entrance: its own leg budget
    searching_since = body.ticks
    for label, point in points[1:]:
        if all_found():
            break
        remaining = search_ticks - (body.ticks - searching_since)
        if remaining <= 0:
            reason = "time_up"
            break
        leg(label, point, remaining)
    if all_found():
        reason = "all_found"
    elif body.ticks - searching_since >= search_ticks:
        reason = "time_up"
    found = tuple(i for i in items if log.has_seen(i, location.name))
    missed = tuple(i for i in items if log.missed_on_arrival(i, location.name, since))
    return SearchResult(location.name, found, tuple(i for i in items if i not in found), tuple(visited),
                        body.ticks - start, reason, missed_on_arrival=missed, unreachable=tuple(unreachable))
