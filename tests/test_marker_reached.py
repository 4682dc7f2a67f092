"""The walker's model ends a mission at an exit marker exactly where the game does: teleport motion
asks ``marker_reached`` at the model's feet, the mock (and Malmo) test the body's feet, so the two
must agree on every point, above a marker's height (a slab, a carpet) and at the tolerance's edge.
The mock runs as a real server for the teleporting walker's own test."""

from __future__ import annotations

import math
import random

from harness.agent.body import Body
from harness.agent.motion import TICK_REACH, Teleporting, marker_reached
from harness.agent.session import client_for, mission_factory, navigator
from harness.agent.walker_model import WalkerModel, f32
from harness.config import config_from_mapping
from mock_minecraft.mission import Handler
from mock_minecraft.player import Player
from mock_minecraft.quits import ReachingPosition

MARKERS = [(0.0, 4.0, 620.0, 5.0), (50.0, 4.0, 595.0, 0.3), (12.5, 4.5, 600.25, 1.0)]


def _game_says(x: float, y: float, z: float) -> bool:
    quit_ = ReachingPosition(Handler("AgentQuitFromReachingPosition", {}, tuple(
        Handler("Marker", {"x": repr(mx), "y": repr(my), "z": repr(mz), "tolerance": repr(tol),
                           "description": f"exit {i}"})
        for i, (mx, my, mz, tol) in enumerate(MARKERS))))

    class At:                       # what check() reads of a mission: its player
        player = Player("Agent", x, y, z, 0.0, 0.0)

    return quit_.check(At()) is not None


def _points() -> list[tuple[float, float, float]]:
    """Points around each marker: across its tolerance's edge (within a few 32-bit roundings of
    it), and a little above or below its height, the walker's feet on a carpet or a slab."""
    rng = random.Random(7)
    out = []
    for mx, my, mz, tol in MARKERS:
        edge = f32(tol)
        for _ in range(300):
            heading = rng.uniform(0.0, 2 * math.pi)
            lift = rng.choice([0.0, 0.0625, 0.5, -0.5, 1.0])
            distance = edge + rng.choice([-1, 1]) * rng.choice([1e-9, 1e-8, 1e-7, 3e-7, 1e-3, 0.2])
            across = math.sqrt(max(distance * distance - lift * lift, 0.0))
            out.append((mx + across * math.sin(heading), my + lift, mz + across * math.cos(heading)))
        # just inside the tolerance across, but lifted out of it
        out.append((mx + tol - 0.01, my + 0.5, mz))
    return out


def test_the_model_and_the_game_end_the_mission_at_the_same_points():
    points = _points()
    disagree = [p for p in points if marker_reached(*p, MARKERS) != _game_says(*p)]
    assert disagree == []
    reached = sum(_game_says(*p) for p in points)
    assert 0 < reached < len(points)        # both sides of the edge were tried


def test_height_counts_and_the_distance_is_a_32_bit_float():
    mx, my, mz, tol = MARKERS[0]
    assert marker_reached(mx + tol - 0.01, my, mz, MARKERS)
    assert not marker_reached(mx + tol - 0.01, my + 0.5, mz, MARKERS)     # 5.015 away, on a slab
    # a double just beyond 5 whose 32-bit float is 5: the game ends the mission there
    beyond = math.nextafter(5.0, 6.0) * (1 + 1e-8)
    assert beyond > tol and f32(beyond) == tol
    assert marker_reached(mx + beyond, my, mz, MARKERS) and _game_says(mx + beyond, my, mz)


def test_a_teleporting_walker_asks_it_at_its_feet_and_skips_no_tick_it_could_reach_one(world, mock):
    """``Teleporting.reaches_exit`` on a real mission: the answer is ``marker_reached`` at the
    model's feet, height included, and looking only every few ticks never misses the first tick
    a walker coming straight at a marker as fast as a tick allows is within its tolerance."""
    cfg = config_from_mapping({"agent": {"motion": "teleport"}, "backend": {"kind": "mock"}})
    nav = navigator(world, cfg)
    ex, ey, ez, tol = nav.markers[0]
    with client_for(mock, cfg) as client:
        body = Body(client, client.start_mission(mission_factory(world, cfg, map_name="high", seed=3)(
            nav.safe_point(111.0, 713.0))))
        body.wait_for_position()

        def walker_at(x: float, y: float, z: float) -> Teleporting:
            walk = Teleporting(body, nav.block_map(body), nav.markers, ey, nav.settings.gains.turn_speed_degs)
            walk.model = WalkerModel.at(x, y, z, 0.0)
            return walk

        assert walker_at(ex + tol - 0.01, ey, ez).reaches_exit()
        assert not walker_at(ex + tol - 0.01, ey + 0.5, ez).reaches_exit()       # on a slab
        beyond = math.nextafter(5.0, 6.0) * (1 + 1e-8)
        assert walker_at(ex + beyond, ey, ez).reaches_exit()                      # 5 as a float
        for lift in (0.0, 0.5):
            walk = walker_at(ex + 12.0, ey + lift, ez)
            first = None
            for tick in range(40):           # TICK_REACH a tick, straight at the marker
                d = 12.0 - TICK_REACH * tick
                walk.model = WalkerModel.at(ex + d, ey + lift, ez, 0.0)
                walk.model.ticks = tick
                if walk.reaches_exit():
                    first = tick
                    break
            expected = next(t for t in range(40) if marker_reached(ex + 12.0 - TICK_REACH * t, ey + lift, ez,
                                                                  nav.markers))
            assert first == expected, lift
