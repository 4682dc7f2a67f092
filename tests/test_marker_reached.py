"""The walker's model ends a mission at an exit marker exactly where the game does: teleport motion
asks ``marker_reached`` at the model's feet, the mock (and Malmo) test the body's feet, so the two
must agree on every point, above a marker's height (a slab, a carpet) and at the tolerance's edge."""

from __future__ import annotations

import math
import random

from harness.agent.motion import marker_reached
from harness.agent.walker_model import f32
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
