"""One plan run: one Malmo mission in which the agent visits a plan's locations and searches them.

As the authors did, every plan run is its own mission, with the agent placed where the previous
run's search ended. The locations are visited in the configured route order; the run fails at the
first location where an item is not found. Afterwards the agent walks to the nearest exit marker,
which ends the mission (``AgentQuitFromReachingPosition``). Everything seen on the way counts.
When the client has a recorder, the run is annotated in the record: a ``plan_run_start`` note (the
plan, the start, route mode, motion) and a ``plan_run_end`` note (the whole result).
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from clt_world import World
from harness.agent.body import Body, MissionOver
from harness.agent.navigation import Navigator, Point
from harness.agent.route import listed_route, shortest_route
from harness.agent.search import SearchResult, search_location
from harness.agent.sightings import SightingLog
from harness.malmo.client import MalmoEnvClient

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlanVisit:
    """Go to ``location`` and look for ``items`` there."""
    location: str
    items: tuple[str, ...]


@dataclass(frozen=True)
class PlanRunResult:
    success: bool
    route: tuple[str, ...]
    searches: tuple[SearchResult, ...]
    sightings: tuple[tuple[str, str], ...]         # every (item, location) seen in this run
    failed_searches: tuple[tuple[str, str], ...]   # (item, location) looked for and not seen
    start: Point                                   # where the agent stood at the mission's start
    end: Point                                     # where the search ended: the next run starts here
    end_reason: str                                # exited | time_up | quit
    ticks: int                                     # game ticks of the mission
    distance_cm: int                               # Minecraft's DistanceTravelled over the mission
    path_blocks: float                             # length of the path walked (teleporting: the walker's)
    steps: int
    wall_s: float
    server_s: float                                # of wall_s, waiting on the MalmoEnv server
    motion: str                                    # continuous | teleport
    route_mode: str                                # listed | shortest
    path: tuple[Point, ...] = ()                   # observed positions, when asked for (pictures)

    def found(self) -> dict[str, bool]:
        return {item: item in s.found for s in self.searches for item in s.found + s.not_found}


def order_route(plan: Sequence[PlanVisit], here: Point, world: World, nav: Navigator, mode: str) -> list[str]:
    names = [v.location for v in plan if v.items]
    entrances = {loc.name: loc.entrance for loc in world.town.all_locations}
    if mode == "listed":
        return listed_route(names, entrances, here)
    if mode == "shortest":
        return shortest_route(names, here, entrances, nav.route_distance)
    raise ValueError(f"route {mode!r} is not one of listed, shortest")


def run_plan(client: MalmoEnvClient, world: World, nav: Navigator, *, map_name: str,
             plan: Sequence[PlanVisit], start: Point, mission_for: Callable[[Point], str],
             route_mode: str = "listed", search_ticks: int = 1200, identification: str = "narrowed",
             location_lookup: str = "map", keep_path: bool = False) -> PlanRunResult:
    """Run ``plan`` in a new mission built by ``mission_for(agent_position)``; every location of the
    plan must be on ``map_name`` (:class:`~clt_world.town.NotOnMap` before any mission starts).

    ``identification``: how what is seen is matched to display names and ``location_lookup``: which
    location it is filed under (both: see :class:`SightingLog`);
    ``keep_path``: also return every observed position (for pictures of the run).
    """
    for visit in plan:
        world.town.location_on(map_name, visit.location)
    t0 = time.perf_counter()
    wait0 = client.wait_seconds
    start = nav.safe_point(*start)
    if client.recorder is not None:
        client.recorder.note("plan_run_start", map=map_name, visits=list(plan), start=start,
                             route_mode=route_mode, motion=nav.settings.motion, identification=identification,
                             location_lookup=location_lookup)
    sightings = SightingLog(world.items, world.town, map_name, identification=identification,
                            lookup=location_lookup)
    first = client.start_mission(mission_for(start))
    body = Body(client, first, sightings, keep_trace=keep_path, time_limit_ticks=client.time_limit_ticks)
    visits = {v.location: v.items for v in plan}
    searches: list[SearchResult] = []
    order: list[str] = []
    end_reason = "quit"
    end = start
    phase = "search"
    try:
        body.wait_for_position()
        start = end = body.position
        order = order_route(plan, body.position, world, nav, route_mode)
        for name in order:
            result = search_location(nav, body, sightings, world.town.location(name), visits[name], search_ticks)
            searches.append(result)
            log.debug("searched %s: found %s, not found %s (%s)", name, result.found, result.not_found,
                      result.reason)
            if not result.success:
                break
        end = body.position
        phase = "exit"
        ex, ez, _tol = nav.nearest_exit(*end)
        nav.walk_to(body, (ex, ez), avoid_exits=False)
    except MissionOver:
        # Reaching the exit ends the mission on purpose; during the search only the time limit does.
        end_reason = "exited" if phase == "exit" else "time_up"
        if phase == "search" and body.obs.has_position:
            end = body.position
    finally:
        if not client.done:
            client.quit_mission()
    complete = len(searches) == len(order) and all(s.success for s in searches)
    failed = tuple((item, s.location) for s in searches for item in s.not_found)
    result = PlanRunResult(
        success=complete, route=tuple(order), searches=tuple(searches), sightings=sightings.pairs(),
        failed_searches=failed, start=start, end=end, end_reason=end_reason, ticks=body.stats.ticks,
        distance_cm=body.stats.distance_cm, path_blocks=round(body.stats.path_blocks, 3),
        steps=body.stats.steps, wall_s=time.perf_counter() - t0, server_s=client.wait_seconds - wait0,
        motion=nav.settings.motion, route_mode=route_mode, path=_observed_path(body) if keep_path else ())
    if client.recorder is not None:   # the path is in the record's steps already
        client.recorder.note("plan_run_end", **dataclasses.asdict(dataclasses.replace(result, path=())))
    return result


def _observed_path(body: Body) -> tuple[Point, ...]:
    points = [(x, z) for _, x, z, _, _ in body.trace or () if x is not None and z is not None]
    if body.obs.has_position:
        points.append(body.position)
    return tuple(points)
