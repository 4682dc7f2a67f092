"""The agent in the game: real mock servers over TCP, real missions from mission_xml.

Each test starts ``python -m mock_minecraft`` as a subprocess (harness.malmo.backends) and drives
it through the harness's own MalmoEnv client, exactly as a trial would.
"""

from __future__ import annotations

import dataclasses
import socket

import numpy as np
import pytest

import mission_xml
from harness.agent.body import Body
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.route import listed_route
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import config_from_mapping
from harness.malmo.backends import MockServer, mock_servers
from harness.malmo.client import MalmoEnvClient, MalmoUnavailable

SEED = 3
START = (111.0, 713.0)   # the crossroads in the middle of the town


def config(motion: str = "continuous", **agent):
    return config_from_mapping({"agent": {"motion": motion, **agent}, "backend": {"kind": "mock"}})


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
    # an item whose type is drawn only once, so the sighting can only come from this placement,
    # lying near the middle of the lake, which the search pattern passes
    middle = world.town.location("lake").middle
    lake = min((p for p in by_loc["lake"] if len(world.items.names_of_type(p.malmo_type)) == 1
                and p.malmo_type != "air"), key=lambda p: np.hypot(p.x + 0.5 - middle[0], p.z + 0.5 - middle[1]))
    result = plan_run(world, mock, config("continuous"), [PlanVisit("lake", (lake.name,))])
    assert result.success, result.searches
    assert (lake.name, "lake") in result.sightings
    assert result.searches[0].found == (lake.name,)
    assert result.end_reason == "exited"          # walked out through an exit marker
    assert (result.motion, result.route_mode) == ("continuous", "listed")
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


def test_a_plan_with_a_location_off_the_map_is_refused_before_any_mission(world):
    from clt_world.town import NotOnMap

    cfg = config("teleport")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]                    # nothing listens: a mission would fail to start
    client = MalmoEnvClient("127.0.0.1", port, connect_timeout=1)
    with pytest.raises(NotOnMap, match="'farm' is not on the low map"):
        run_plan(client, world, navigator(world, cfg), map_name="low", plan=[PlanVisit("farm", ("cake",))],
                 start=START, mission_for=mission_factory(world, cfg, map_name="low", seed=SEED))
    assert client.resets == 0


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


def with_extra_blocks(xml: str, cuboids: list[tuple[str, int, int, int, int, int, int]]) -> str:
    """The mission with obstacles drawn after everything else (still valid against the schema)."""
    extra = "".join(f'<DrawCuboid type="{t}" x1="{x1}" y1="{y1}" z1="{z1}" x2="{x2}" y2="{y2}" z2="{z2}"/>'
                    for t, x1, y1, z1, x2, y2, z2 in cuboids)
    out = xml.replace("</DrawingDecorator>", extra + "</DrawingDecorator>", 1)
    mission_xml.validate_mission(out)
    return out


@pytest.mark.parametrize("obstacle", [
    # a fence (1.5 high, cannot be jumped) across most of the street, open at its east end
    [("fence", 115, 4, 684, 122, 4, 684)],
    # a stone wall two high across the street but for a one-block gap at x 119
    [("stone", 115, 4, 684, 118, 5, 684), ("stone", 120, 4, 684, 125, 5, 684)],
])
def test_both_motions_detour_round_what_blocks_the_street_the_same_way(world, mock, obstacle):
    start, target = (120.0, 690.0), (120.0, 678.0)    # north along the street at x 116..124
    blocked = {(x, z) for _t, x1, _y1, z1, x2, _y2, z2 in obstacle
               for x in range(x1, x2 + 1) for z in range(z1, z2 + 1)}
    assert (120, 684) in blocked                        # the straight way is shut
    runs = {}
    for motion in ("continuous", "teleport"):
        cfg = config(motion)
        nav = navigator(world, cfg)
        xml = with_extra_blocks(mission_factory(world, cfg, map_name="high", seed=SEED)(start), obstacle)
        trace = []
        with client_for(mock, cfg) as client:
            body = Body(client, client.start_mission(xml), trace.append)
            body.wait_for_position()
            leg = nav.walk_to(body, target)
        assert leg.outcome == "reached", motion
        assert np.hypot(body.position[0] - target[0], body.position[1] - target[1]) < cfg.agent.waypoint_tolerance
        points = [(o.x, o.z) for o in trace if o.has_position]
        # the body (0.6 wide) never overlaps a blocked column, at any observed position
        for x, z in points:
            cols = {(int(np.floor(x + dx)), int(np.floor(z + dz))) for dx in (-0.3, 0.3) for dz in (-0.3, 0.3)}
            assert not cols & blocked, (motion, x, z)
        # where the path crosses the obstacle's row
        crossing = next(x for (x, z), (_, z2) in zip(points, points[1:]) if z >= 685 and z2 < 685)
        runs[motion] = (leg.ticks, body.stats.distance_cm, crossing)
    (walk_ticks, walk_cm, walk_x), (hop_ticks, hop_cm, hop_x) = runs["continuous"], runs["teleport"]
    assert abs(walk_x - hop_x) < 1.5                    # through the same gap
    assert hop_ticks == pytest.approx(walk_ticks, rel=0.25) and hop_cm == pytest.approx(walk_cm, rel=0.15)


def test_legs_keep_away_from_the_exit_markers(world, mock):
    # along the north street to the landfill: the plain shortest path runs through the exit at
    # (50, 595), which would end the mission; the agent's leg goes round it and the mission runs on
    start, target = (20.0, 592.0), world.town.location("landfill").entrance
    exits = [(m.x, m.z, m.tolerance) for m in mission_xml.exit_markers()]

    def closest(points):
        return min(np.hypot(x - ex, z - ez) - tol for x, z in points for ex, ez, tol in exits)

    assert closest(world.paths.path(start, target)) < 0               # the plain path would quit
    cfg = config("continuous")
    trace = []
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name="high", seed=SEED)
    with client_for(mock, cfg) as client:
        body = Body(client, client.start_mission(build(nav.safe_point(*start))), trace.append)
        body.wait_for_position()
        leg = nav.walk_to(body, target)
    assert leg.outcome == "reached" and not body.done                  # the mission is still running
    assert closest([(o.x, o.z) for o in trace if o.has_position]) > 0   # never within an exit's reach


def test_search_time_limit_ends_the_search(world, mock):
    by_loc = placed_by_location(world, "low", SEED)
    at_landfill = {p.malmo_type for p in by_loc["landfill"]}
    absent = next(p for p in by_loc["house"] if p.malmo_type not in at_landfill)
    cfg = config("continuous", search_seconds=2.0)     # 40 ticks: the pattern cannot be finished
    result = plan_run(world, mock, cfg, [PlanVisit("landfill", (absent.name,))])
    search = result.searches[0]
    assert search.reason == "time_up" and not search.success
    assert len(search.points_visited) < 6
    assert result.failed_searches == ((absent.name, "landfill"),)


def grid_distances(maze, sources):
    """Walking distances (blocks, cell centre to cell centre, 4 neighbours) from each source cell to
    every cell, by scipy's Dijkstra over the free cells: a measure independent of the harness's A*."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    rows, cols = maze.shape
    dx, dz = maze.cell_size
    free = ~maze.blocked
    a, b, w = [], [], []
    for r in range(rows):
        for c in range(cols):
            for rr, cc, cost in ((r + 1, c, dz), (r, c + 1, dx)):
                if rr < rows and cc < cols and free[r, c] and free[rr, cc]:
                    a.append(r * cols + c)
                    b.append(rr * cols + cc)
                    w.append(cost)
    graph = coo_matrix((w, (a, b)), shape=(rows * cols, rows * cols)).tocsr()
    return dijkstra(graph, directed=False, indices=[r * cols + c for r, c in sources])


def test_shortest_route_is_recorded_and_shortest(world, mock):
    import itertools

    by_loc = placed_by_location(world, "low", SEED)
    names = ["restaurant", "house", "church"]          # their straight-line best order walks 17 blocks more
    plan = [PlanVisit(n, (by_loc[n][0].name,)) for n in names]
    cfg = config("teleport", route="shortest")
    result = plan_run(world, mock, cfg, plan)
    nav = navigator(world, cfg)
    ent = {n: world.town.location(n).entrance for n in names}
    start = nav.safe_point(*START)
    maze = nav.safe.maze                               # the exit zones are kept clear, as the agent does
    points = {"start": start, **ent}
    cells = {k: maze.nearest_free(*p) for k, p in points.items()}
    dist = grid_distances(maze, list(cells.values()))
    index = {k: i for i, k in enumerate(cells)}

    def length(order):
        legs = ["start", *order]
        return sum(dist[index[a], cells[b][0] * maze.shape[1] + cells[b][1]] for a, b in zip(legs, legs[1:]))

    lengths = sorted((length(order), order) for order in itertools.permutations(names))
    (best_length, best), (second_length, _) = lengths[0], lengths[1]
    assert second_length > best_length + 1            # one clear best order
    assert result.route == best
    listed = listed_route(names, ent, start)
    assert length(listed) > best_length + 1           # so the listed order would not pass for it


def test_the_search_walks_the_authors_pattern_five_blocks_in_from_each_edge(world, mock):
    from harness.agent.search import search_location
    from harness.agent.sightings import SightingLog

    landfill = world.town.location("landfill")
    r, (xm, zm) = landfill.rect, landfill.middle
    authors = {"entrance": landfill.entrance, "middle": (xm, zm), "north": (xm, r.zmin + 5),
               "east": (r.xmax - 5, zm), "south": (xm, r.zmax - 5), "west": (r.xmin + 5, zm)}
    by_loc = placed_by_location(world, "low", SEED)
    at_landfill = {p.malmo_type for p in by_loc["landfill"]}
    absent = next(p for p in by_loc["house"] if p.malmo_type not in at_landfill)
    cfg = config("teleport")
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name="low", seed=SEED)
    with client_for(mock, cfg) as client:
        sightings = SightingLog(world.items, world.town, "low")
        body = Body(client, client.start_mission(build(nav.safe_point(*START))), sightings, keep_trace=True)
        body.wait_for_position()
        result = search_location(nav, body, sightings, landfill, (absent.name,), search_ticks(cfg))
    assert result.points_visited == tuple(authors) and result.not_found == (absent.name,)
    seen = [(x, z) for _, x, z, _, _ in body.trace if x is not None] + [body.position]
    for label, point in authors.items():
        closest = min(np.hypot(x - point[0], z - point[1]) for x, z in seen)
        assert closest <= cfg.agent.waypoint_tolerance, (label, point, closest)


def test_client_runs_missions_back_to_back_on_one_connection(world, mock):
    cfg = config("teleport")
    build = mission_factory(world, cfg, map_name="low", seed=SEED)
    client = client_for(mock, cfg)
    with client:
        first = client.start_mission(build(START))
        assert first.has_position and (first.x, first.z) == pytest.approx(START, abs=0.01)
        step = client.step(["tp 120.5 4 713.5"])
        assert step.fresh and not step.done
        assert (step.observation.x, step.observation.z) == pytest.approx((120.5, 713.5))
        client.quit_mission()
        assert client.done
        second = client.start_mission(build((50.0, 700.0)))
        assert client.resets == 2 and second.has_position
        assert second.distance_travelled == 0       # a new mission: a new world and fresh stats
        assert client.step([]).observation.total_time >= second.total_time
    assert client._conn is None


def test_clt_walk_prints_a_trace_and_draws_the_path(tmp_path, clt_dir):
    import subprocess
    import sys

    from harness import PROJECT_ROOT

    png = tmp_path / "walk.png"
    out = subprocess.run([sys.executable, "-m", "harness", "walk", "--config", "configs/demo.yaml", "--map", "low",
                          "--to", "church", "--motion", "continuous", "--every", "10", "--png", str(png)],
                         capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("walk from") and "church entrance (71.0, 768.0)" in lines[0]
    rows = [l.split() for l in lines[2:] if l.strip() and l.strip()[0].isdigit()]
    assert len(rows) > 10 and all(r[4] == "turn" for r in rows)   # tick x z yaw  turn v; move v
    assert any(l.startswith("outcome: reached") for l in lines)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_plan_run_is_a_function_of_its_inputs(world, mock):
    by_loc = placed_by_location(world, "low", SEED)
    plan = [PlanVisit("church", (by_loc["church"][0].name,)), PlanVisit("brewery", (by_loc["brewery"][0].name,))]
    cfg = config("continuous")
    runs = [plan_run(world, mock, cfg, plan) for _ in range(2)]
    same = [dataclasses.replace(r, wall_s=0.0, server_s=0.0) for r in runs]
    assert same[0] == same[1]
    assert runs[0].ticks > 0 and runs[0].sightings
