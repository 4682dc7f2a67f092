"""The agent in the game: real mock servers over TCP, real missions from mission_xml.

Each test starts ``python -m mock_minecraft`` as a subprocess (harness.malmo.backends) and drives
it through the harness's own MalmoEnv client, exactly as a trial would.
"""

from __future__ import annotations

import socket

import numpy as np
import pytest

import mission_xml
from harness.agent.body import Body
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import config_from_mapping
from harness.malmo.backends import MockServer, mock_servers
from harness.malmo.client import MalmoEnvClient, MalmoUnavailable

SEED = 3
START = (111.0, 713.0)   # the crossroads in the middle of the town


def config(motion: str = "continuous", **agent):
    return config_from_mapping({"agent": {"motion": motion, **agent}, "backend": {"kind": "mock"}})


@pytest.fixture(scope="module")
def mock():
    server = MockServer()
    yield server.address
    server.stop()


@pytest.fixture(scope="module")
def lagged_mock():
    server = MockServer(lag_ticks=3)
    yield server.address
    server.stop()


def walk(world, address, cfg, target, start=START, map_name="high"):
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name=map_name, seed=SEED)
    with client_for(address, cfg) as client:
        body = Body(client, client.start_mission(build(nav.safe_point(*start))))
        body.wait_for_position()
        leg = nav.walk_to(body, target)
        return leg, body


def test_reaches_every_entrance_in_continuous_mode(world, mock):
    cfg = config("continuous")
    tolerance = cfg.agent.waypoint_tolerance
    for loc in world.town.all_locations:
        leg, body = walk(world, mock, cfg, loc.entrance)
        x, z = body.position
        assert leg.outcome == "reached", f"{loc.name}: {leg}"
        assert np.hypot(x - loc.entrance[0], z - loc.entrance[1]) < tolerance, loc.name
        assert body.stats.distance_cm > 0


def test_lagged_observations_still_reach_the_target(world, lagged_mock):
    leg, body = walk(world, lagged_mock, config("continuous"), world.town.location("farm").entrance)
    assert leg.outcome == "reached"


def test_teleport_mode_reaches_the_target_in_fewer_steps(world, mock):
    target = world.town.location("brewery").entrance
    walked, body_w = walk(world, mock, config("continuous"), target)
    hopped, body_t = walk(world, mock, config("teleport"), target)
    assert walked.outcome == hopped.outcome == "reached"
    assert np.hypot(body_t.position[0] - target[0], body_t.position[1] - target[1]) < 1.0
    assert body_t.stats.steps * 3 < body_w.stats.steps


def dead_end(world) -> tuple[float, float]:
    """A free cell with a single free neighbour (the end of a corridor)."""
    maze = world.maze
    for r, c in maze.free_cells:
        r, c = int(r), int(c)
        free = [(r + dr, c + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if maze.is_free((r + dr, c + dc))]
        if len(free) == 1:
            return maze.centre((r, c))
    raise AssertionError("the town maze has no dead end")


def test_start_in_a_dead_end_still_gets_out(world, mock):
    start = dead_end(world)
    leg, body = walk(world, mock, config("continuous"), world.town.location("church").entrance, start=start)
    assert leg.outcome == "reached"


def placed_by_location(world, map_name, seed):
    out: dict[str, list] = {}
    for p in mission_xml.item_placements(world, map_name, seed, "every_item"):
        out.setdefault(p.location, []).append(p)
    return out


def plan_run(world, address, cfg, plan, map_name="low", start=START):
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name=map_name, seed=SEED)
    with client_for(address, cfg) as client:
        return run_plan(client, world, nav, map_name=map_name, plan=plan, start=start, mission_for=build,
                        route_mode=cfg.agent.route, search_ticks=search_ticks(cfg))


def test_a_placed_item_is_found_at_its_location(world, mock):
    by_loc = placed_by_location(world, "low", SEED)
    # an item whose type is drawn only once, so the sighting can only come from this placement
    lake = [p for p in by_loc["lake"] if len(world.items.names_of_type(p.malmo_type)) == 1][0]
    result = plan_run(world, mock, config("continuous"), [PlanVisit("lake", (lake.name,))])
    assert result.success, result.searches
    assert (lake.name, "lake") in result.sightings
    assert result.searches[0].found == (lake.name,)
    assert result.end_reason == "exited"          # walked out through an exit marker
    assert result.ticks > 0 and result.distance_cm > 0


def test_an_absent_item_is_a_failed_search(world, mock):
    by_loc = placed_by_location(world, "low", SEED)
    at_church = {p.malmo_type for p in by_loc["church"]}
    # an item that is nowhere near the church: drawn at the landfill, its type not drawn at the church
    absent = next(p for p in by_loc["landfill"] if p.malmo_type not in at_church)
    result = plan_run(world, mock, config("teleport"), [PlanVisit("church", (absent.name,))])
    assert not result.success
    assert result.failed_searches == ((absent.name, "church"),)
    assert result.searches[0].points_visited == ("entrance", "middle", "north", "east", "south", "west")
    assert (absent.name, "church") not in result.sightings


def test_plan_fails_at_the_first_item_not_found(world, mock):
    by_loc = placed_by_location(world, "low", SEED)
    at_church = {p.malmo_type for p in by_loc["church"]}
    absent = next(p for p in by_loc["landfill"] if p.malmo_type not in at_church)
    present = by_loc["restaurant"][0]
    plan = [PlanVisit("church", (absent.name,)), PlanVisit("restaurant", (present.name,))]
    result = plan_run(world, mock, config("teleport", route="listed"), plan)
    assert result.route == ("church", "restaurant") or result.route == ("restaurant", "church")
    assert not result.success
    first_failure = next(i for i, s in enumerate(result.searches) if not s.success)
    assert first_failure == len(result.searches) - 1   # nothing searched after the failure


def test_next_run_starts_where_the_search_ended(world, mock):
    by_loc = placed_by_location(world, "low", SEED)
    item = by_loc["house"][0]
    cfg = config("teleport")
    first = plan_run(world, mock, cfg, [PlanVisit("house", (item.name,))])
    second = plan_run(world, mock, cfg, [PlanVisit("house", (item.name,))], start=first.end)
    house = world.town.location("house")
    assert house.rect.contains(*first.end, margin=3)
    assert np.hypot(second.start[0] - first.end[0], second.start[1] - first.end[1]) < 0.01


def test_nothing_outlives_the_backend():
    with mock_servers(2) as addresses:
        procs = [a for a in addresses]
        for a in procs:
            with socket.create_connection((a.host, a.port), timeout=2):
                pass
    for a in procs:
        with pytest.raises(OSError):
            socket.create_connection((a.host, a.port), timeout=1).close()


def test_no_server_is_one_clear_error():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]   # closed again when the block ends: nothing listens there
    client = MalmoEnvClient("127.0.0.1", port, connect_timeout=1.0)
    with pytest.raises(MalmoUnavailable, match=rf"no Malmo at 127\.0\.0\.1:{port} — start Minecraft with "
                                               rf"launchClient\.sh -port {port} -env, or use --backend mock"):
        client.connect()
