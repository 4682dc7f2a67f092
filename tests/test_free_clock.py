"""The mock under ``--clock free`` (the world ticks on the wall clock, as a real client's does), and
the agent under it: real mock processes over TCP, real missions from mission_xml.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

import mission_xml
from harness.agent.body import Body
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.config import config_from_mapping
from harness.malmo.backends import MockServer, mock_args
from harness.malmo.client import mission_init_document
from harness.malmo.observation import parse_observation
from harness.malmo.protocol import Connection

SEED = 3
START = (111.0, 713.0)   # the crossroads in the middle of the town


def config(ms_per_tick: int, motion: str = "continuous", **backend):
    return config_from_mapping({"agent": {"motion": motion}, "mission": {"ms_per_tick": ms_per_tick},
                                "backend": {"kind": "mock", "mock_clock": "free", **backend}})


@pytest.fixture(scope="module")
def free_mock():
    """The free clock as Malmo's: a Step waits for a tick it has not returned."""
    server = MockServer(extra_args=["--clock", "free"])
    yield server.address
    server.stop()


@pytest.fixture(scope="module")
def answering_mock():
    """The free clock with Steps that answer at once (no observation when no tick passed)."""
    server = MockServer(extra_args=["--clock", "free", "--no-step-wait"])
    yield server.address
    server.stop()


def start_body(world, address, cfg, start=START, map_name="high"):
    nav = navigator(world, cfg)
    build = mission_factory(world, cfg, map_name=map_name, seed=SEED)
    client = client_for(address, cfg)
    client.connect()
    body = Body(client, client.start_mission(build(nav.safe_point(*start))))
    body.wait_for_position()
    return nav, client, body


def walk(world, address, cfg, target, start=START):
    nav, client, body = start_body(world, address, cfg, start)
    with client:
        return nav.walk_to(body, target), body


def assert_reached(world, leg, body, target, cfg, name):
    assert leg.outcome == "reached", f"{name}: {leg}"
    x, z = body.position
    assert np.hypot(x - target[0], z - target[1]) < cfg.agent.waypoint_tolerance, name


# -- the mock's free clock --------------------------------------------------------------------------

def raw_mission(world, address, cfg):
    """A Connection with a mission started on it (its MissionInit answered), and the MissionInit."""
    xml = mission_factory(world, cfg, map_name="high", seed=SEED)(START)
    document = mission_init_document(xml, "free-clock-test")
    conn = Connection(address.host, address.port, 5.0, 30.0)
    return conn, document


def test_a_step_sent_faster_than_the_ticks_returns_each_ticks_observation_once(world, free_mock):
    cfg = config(50)
    nav, client, body = start_body(world, free_mock, cfg)
    with client:
        replies = [client.step([]) for _ in range(20)]      # as fast as the socket allows
    assert all(r.fresh for r in replies)                    # never an empty reply
    times = [r.observation.total_time for r in replies]
    assert times == list(range(times[0], times[0] + 20))    # every tick, each once


def test_the_world_runs_between_steps_and_a_step_returns_the_latest_observation(world, answering_mock):
    cfg = config(100, mock_step_waits=False)
    nav, client, body = start_body(world, answering_mock, cfg)
    with client:
        steps, first = body.stats.steps, body.ticks
        while body.ticks < first + 5:
            body.act([])
        assert body.stats.steps - steps > 2 * (body.ticks - first)   # the same observation, again and again
        before = body.ticks
        time.sleep(0.5)                      # five ticks' worth of wall time with no Step at all
        after = client.step([]).observation.total_time - body.stats.first_ticks
        assert after - before >= 4           # several ticks on in one Step


def test_commands_act_after_the_observation_their_step_returns(world, free_mock):
    cfg = config(50)
    nav, client, body = start_body(world, free_mock, cfg)
    with client:
        here = body.position
        reply = client.step(["tp 120.5 4 713.5"])
        if reply.fresh:                       # produced before the tp ran
            assert (reply.observation.x, reply.observation.z) == pytest.approx(here)
        later = reply
        for _ in range(10_000):
            if (later.observation.x, later.observation.z) == pytest.approx((120.5, 713.5)):
                break
            later = client.step([])
        assert (later.observation.x, later.observation.z) == pytest.approx((120.5, 713.5))
        assert later.observation.total_time > reply.observation.total_time


def test_continuous_turns_integrate_wall_time(world, free_mock):
    """``turn 1`` for a tick turns ``turnSpeedDegs / 20`` degrees per MsPerTick of wall time: with jittered
    tick lengths the turn per tick varies, within the jitter."""
    from mission_xml.handlers import TURN_SPEED_DEGS

    server = MockServer(extra_args=["--clock", "free", "--tick-jitter", "0.5"])
    try:
        cfg = config(20)
        nav, client, body = start_body(world, server.address, cfg)
        with client:
            per_tick = TURN_SPEED_DEGS / 20.0
            last, turns = body.obs, []
            body.act(["turn 1"])
            while len(turns) < 12:
                obs = client.step([]).observation
                if obs.total_time == last.total_time + 1:
                    turns.append(obs.yaw - last.yaw)
                last = obs
        turns = turns[2:]                    # from the tick after the turn began
        assert all(0.5 * per_tick - 1e-3 <= (t % 360) <= 1.5 * per_tick + 1e-3 for t in turns), turns
        assert len({round(t % 360, 3) for t in turns}) > 1, turns   # not one fixed step per tick
    finally:
        server.stop()


def test_a_starting_mission_has_no_frame_and_a_busy_client_refuses_a_mission(world):
    server = MockServer(extra_args=["--clock", "free", "--start-delay", "4"])
    conn = None
    try:
        cfg = config(50)
        conn, document = raw_mission(world, server.address, cfg)
        assert conn.mission_init(document, "free-clock-test:0:1:1")[0]
        reply = conn.step("move 1", option=2)  # waits Malmo's 3 s: the world is still being generated
        assert (reply.sent, reply.frame, reply.info) == (0, b"", "")
        frame, done = conn.peek()             # the first frame comes a second later
        assert frame and not done
        reply = conn.step("", option=2)
        assert reply.sent == 1 and parse_observation(reply.info).total_time == 0
        conn.quit()
        # the client is still ending that mission: MALMOBUSY, started flag 0; it is free later
        assert not conn.mission_init(document, "free-clock-test:0:2:1")[0]
        time.sleep(2.2)
        assert conn.mission_init(document, "free-clock-test:0:2:1")[0]
    finally:
        if conn is not None:
            conn.close()
        server.stop()


def repeats_an_observation(world, address, cfg) -> bool:
    """Does a Step right after the first observation bring it back again (no tick passed)?"""
    build = mission_factory(world, cfg, map_name="low", seed=SEED)
    with client_for(address, cfg) as client:
        client.start_mission(build(START))
        return not client.step([]).fresh


def test_walk_trial_and_sweep_backends_start_the_mock_on_the_configured_clock(world, tmp_path):
    from harness.experiment.worker import TrialWorker
    from harness.malmo.backends import services

    for clock, repeats in (("free", True), ("stepped", False)):
        cfg = config_from_mapping({"mission": {"ms_per_tick": 500},
                                   "backend": {"kind": "mock", "mock_clock": clock, "mock_step_waits": False}})
        with services(cfg.backend, 1) as (address,):             # clt walk, clt trial
            assert repeats_an_observation(world, address, cfg) == repeats, clock
        worker = TrialWorker(cfg, tmp_path)                      # the sweep's workers
        try:
            assert repeats_an_observation(world, worker._address(), cfg) == repeats, clock
        finally:
            worker.close()


def test_the_backend_passes_the_clock_options_to_the_mock():
    cfg = config(50, mock_start_delay_s=1.5, mock_tick_jitter=0.2)
    assert mock_args(cfg.backend) == ["--clock", "free", "--start-delay", "1.5", "--tick-jitter", "0.2",
                                      "--spin-us", "0"]
    answering = config(50, mock_step_waits=False)
    assert mock_args(answering.backend)[-3:] == ["--no-step-wait", "--spin-us", "0"]
    assert mock_args(config_from_mapping({"backend": {"kind": "mock"}}).backend) == ["--spin-us", "0"]
    polling = config_from_mapping({"backend": {"kind": "mock", "mock_spin_us": 200}}).backend
    assert mock_args(polling) == ["--spin-us", "200"]


# -- the agent under it ---------------------------------------------------------------------------

def tour(world, address, cfg, names=None):
    """One mission, walking from the middle of the town to every location's entrance in turn (the
    nearest not yet visited next), each a leg of its own; asserts each leg reached its entrance."""
    nav, client, body = start_body(world, address, cfg)
    left = [world.town.location(n) for n in names] if names else list(world.town.all_locations)
    with client:
        while left:
            loc = min(left, key=lambda l: world.paths.distance(body.position, l.entrance))
            left.remove(loc)
            assert_reached(world, nav.walk_to(body, loc.entrance), body, loc.entrance, cfg, loc.name)
        assert not body.done
    return body


def test_walks_reach_every_location_at_ten_times_real_time(world, free_mock):
    body = tour(world, free_mock, config(5))
    assert body.stats.distance_cm > 0


def test_hops_reach_every_location_in_real_time(world, free_mock):
    tour(world, free_mock, config(50, motion="teleport"))


def test_walks_in_real_time(world, free_mock):
    tour(world, free_mock, config(50), ["post office", "school"])


def test_an_observation_repeated_over_many_steps_is_no_stall(world, answering_mock):
    # ticks of 100 ms: every observation comes back for several Steps, while the agent walks north
    # along a clear street; counted in Steps it would look stalled, counted in ticks it is not
    cfg = config(100, mock_step_waits=False)
    start, target = (120.0, 690.0), (120.0, 678.0)
    leg, body = walk(world, answering_mock, cfg, target, start=start)
    assert leg.outcome == "reached" and leg.recoveries == 0
    assert body.stats.steps > 2 * body.stats.ticks


def test_a_plan_run_with_a_start_delay_and_tick_jitter_completes(world):
    cfg = config(5, mock_start_delay_s=1.0, mock_tick_jitter=0.3)
    by_loc: dict[str, list] = {}
    for p in mission_xml.item_placements(world, "low", SEED, "every_item"):
        by_loc.setdefault(p.location, []).append(p)
    middle = world.town.location("lake").middle
    lake = min((p for p in by_loc["lake"] if len(world.items.names_of_type(p.malmo_type)) == 1
                and p.malmo_type != "air"), key=lambda p: np.hypot(p.x + 0.5 - middle[0], p.z + 0.5 - middle[1]))
    server = MockServer(extra_args=mock_args(cfg.backend))
    try:
        with client_for(server.address, cfg) as client:
            result = run_plan(client, world, navigator(world, cfg), map_name="low",
                              plan=[PlanVisit("lake", (lake.name,))], start=START,
                              mission_for=mission_factory(world, cfg, map_name="low", seed=SEED),
                              route_mode=cfg.agent.route, search_ticks=search_ticks(cfg))
    finally:
        server.stop()
    assert result.success, result.searches
    assert (lake.name, "lake") in result.sightings
    assert result.end_reason == "exited"
