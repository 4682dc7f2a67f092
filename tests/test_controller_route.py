"""Pure parts of the agent: the control law and the route order."""

from __future__ import annotations

import itertools
import math
import random

import pytest

from harness.agent.controller import ControlGains, heading_to, steer, wrap180
from harness.agent.route import clockwise_order, listed_route, route_length, shortest_route


@pytest.mark.parametrize("tx, tz, yaw", [(0, 1, 0), (-1, 0, 90), (0, -1, 180), (1, 0, -90)])
def test_heading_follows_minecraft_yaw(tx, tz, yaw):
    assert wrap180(heading_to(0, 0, tx, tz) - yaw) == pytest.approx(0, abs=1e-9)


def test_wrap180():
    assert wrap180(190) == pytest.approx(-170)
    assert wrap180(-190) == pytest.approx(170)
    assert wrap180(180) == pytest.approx(180)
    assert wrap180(720 + 10) == pytest.approx(10)


def test_steer_turns_towards_the_target_and_walks_when_aligned():
    # facing south (+z), target to the west (-x): yaw must increase to 90 => positive turn, no walking yet
    cmd = steer(0, 0, 0, -10, 0, final=False)
    assert cmd.turn > 0 and cmd.move == 0
    # facing west, target to the west: walk at full speed, no turn
    cmd = steer(0, 0, 90, -10, 0, final=False)
    assert cmd.turn == pytest.approx(0, abs=1e-9) and cmd.move == pytest.approx(1)
    # close to the final target: slow down, but not to a crawl
    near = steer(0, 0, 90, -0.5, 0, final=True)
    assert ControlGains().min_move <= near.move < 1


def test_turn_gain_is_a_fraction_of_the_error_per_tick():
    gains = ControlGains(turn_speed_degs=480, turn_gain=0.5)
    cmd = steer(0, 0, 0, -10, 10, final=False, gains=gains)   # 45 degrees off
    assert cmd.turn * 480 / 20 == pytest.approx(0.5 * 45)


ENTRANCES = {name: (float(i * 10), float(i % 3)) for i, name in enumerate(clockwise_order())}


def test_listed_route_keeps_the_clockwise_order_rotated_to_the_nearest_entrance():
    names = ["house", "church", "lake", "farm"]
    here = ENTRANCES["lake"]
    route = listed_route(names, ENTRANCES, here)
    order = [n for n in clockwise_order() if n in names]
    assert route[0] == "lake"
    i = order.index("lake")
    assert route == order[i:] + order[:i]


def test_listed_route_refuses_unknown_locations():
    with pytest.raises(ValueError, match="moon"):
        listed_route(["moon"], ENTRANCES, (0, 0))


@pytest.mark.parametrize("n", [2, 3, 5, 7])
def test_shortest_route_is_optimal(n):
    rng = random.Random(n)
    names = rng.sample(list(ENTRANCES), n)
    pts = {m: (rng.uniform(0, 200), rng.uniform(0, 200)) for m in names}
    here = (rng.uniform(0, 200), rng.uniform(0, 200))
    dist = lambda a, b: abs(a[0] - b[0]) + abs(a[1] - b[1])  # noqa: E731
    route = shortest_route(names, here, pts, dist)
    assert sorted(route) == sorted(names)

    def length(order):
        return dist(here, pts[order[0]]) + sum(dist(pts[a], pts[b]) for a, b in zip(order, order[1:]))

    best = min(length(list(p)) for p in itertools.permutations(names))
    assert length(route) == pytest.approx(best)


def test_shortest_route_heuristic_above_the_exact_limit_is_a_valid_tour():
    rng = random.Random(1)
    names = list(ENTRANCES)[:14]
    pts = {m: (rng.uniform(0, 200), rng.uniform(0, 200)) for m in names}
    route = shortest_route(names, (0, 0), pts, math.dist)
    assert sorted(route) == sorted(names)
    idx = {m: i for i, m in enumerate(sorted(names))}
    start = [math.dist((0, 0), pts[m]) for m in sorted(names)]
    d = [[math.dist(pts[a], pts[b]) for b in sorted(names)] for a in sorted(names)]
    nn_len = route_length([idx[m] for m in route], start, d)
    # 2-opt never makes the nearest-neighbour tour longer
    from harness.agent.route import _nearest_neighbour
    assert nn_len <= route_length(_nearest_neighbour(start, d), start, d) + 1e-9
