"""How far a teleporting walker may go from its body's last look-around: every view cut from it
within that reach is the view the walker would have had, and the reach is all the ranges allow."""

from __future__ import annotations

import itertools
import math
import random

import pytest

from clt_world.mission_terms import BLOCK_LOOK, BLOCK_OBS, ITEM_LOOK, ITEM_OBS
from harness.agent.views import LookAround, look_extents
from harness.malmo.mission_ranges import MissionRanges
from harness.malmo.observation import Entity, Observation

Y = 4.0


def ranges(look: int = 8, item_look: float = 8.0, obs_min=(-3, -1, -3), obs_max=(3, 1, 3),
           item_obs=(3.0, 1.0, 3.0)) -> MissionRanges:
    return MissionRanges(grids={BLOCK_OBS: (obs_min, obs_max), BLOCK_LOOK: ((-look, -1, -look), (look, 1, look))},
                         entities={ITEM_OBS: item_obs, ITEM_LOOK: (item_look, 4.0, item_look)})


def block(x: int, y: int, z: int) -> str:
    """A world where every block names its own position."""
    return f"b{x},{y},{z}"


def grid_at(x: float, z: float, lo: tuple[int, int, int], hi: tuple[int, int, int]) -> tuple[str, ...]:
    """Malmo's grid around the floored feet: x fastest, then z, then y."""
    fx, fy, fz = math.floor(x), math.floor(Y), math.floor(z)
    return tuple(block(fx + dx, fy + dy, fz + dz) for dy in range(lo[1], hi[1] + 1)
                 for dz in range(lo[2], hi[2] + 1) for dx in range(lo[0], hi[0] + 1))


def items_near(items: list[Entity], x: float, z: float, r: tuple[float, float, float]) -> tuple[Entity, ...]:
    return tuple(e for e in items if abs(e.x - x) < r[0] and abs(e.y - Y) < r[1] and abs(e.z - z) < r[2])


def look_from(x: float, z: float, r: MissionRanges, items: list[Entity]) -> LookAround:
    half = r.grids[BLOCK_LOOK][1][0]
    look = r.entities[ITEM_LOOK]
    obs = Observation(x=x, y=Y, z=z, yaw=0.0, name="Agent",
                      grids={BLOCK_LOOK: grid_at(x, z, (-half, -1, -half), (half, 1, half))},
                      entities={ITEM_LOOK: items_near(items, x, z, look)})
    return LookAround(obs, r)


def test_the_reach_is_what_the_grid_and_item_ranges_leave():
    assert look_extents(ranges()).reach == 5                      # a 17-block look, a 7-block view
    assert look_extents(ranges(look=10, item_look=10.0)).reach == 7
    assert look_extents(ranges(look=10)).reach == 5               # the items' look holds it back
    assert look_extents(ranges(item_look=6.0)).reach == 3         # the items' look is the narrower
    assert look_extents(ranges(obs_min=(-4, -1, -2))).reach == 4  # the view's widest side counts
    # the look's items must hold every item the walker's box could pick up (1.425 blocks round it)
    assert look_extents(ranges(item_look=6.0, item_obs=(1.0, 1.0, 1.0))).reach == pytest.approx(6.0 - 1.425)


@pytest.mark.parametrize("r", [ranges(), ranges(item_look=6.0), ranges(obs_min=(-4, -1, -2), obs_max=(2, 1, 3))],
                         ids=["paper", "narrow item look", "lopsided view"])
def test_every_view_within_reach_is_the_walkers_own(r):
    """Bodies at whole, half and odd positions; walkers at every offset up to the reach, the
    corners exactly at it included: the cut grid and items are those the walker's own ranges hold."""
    rng = random.Random(7)
    extents = look_extents(r)
    for bx, bz in [(100.0, 200.0), (100.5, 200.5), (100.99, 200.01), (100.31, 200.77)]:
        items = [Entity("apple", bx + rng.uniform(-9, 9), Y, bz + rng.uniform(-9, 9)) for _ in range(300)]
        items += [Entity("bone", bx + dx, Y, bz + dz) for dx, dz in itertools.product((-8.0, -3.0, 0.0, 3.0, 8.0), repeat=2)]
        look = look_from(bx, bz, r, items)
        steps = [-extents.reach, -extents.reach + 0.01, -2.5, -0.5, 0.0, 0.49, 1.0, extents.reach - 0.01, extents.reach]
        for dx, dz in itertools.product(steps, repeat=2):
            wx, wz = bx + dx, bz + dz
            assert look.covers(wx, wz)
            view = look.view(wx, Y, wz, 0.0, 1)
            assert view.grids[BLOCK_OBS] == grid_at(wx, wz, extents.gmin, extents.gmax), (bx, bz, dx, dz)
            assert set(view.entities[ITEM_OBS]) == set(items_near(items, wx, wz, extents.item_range)), (bx, bz, dx, dz)


def test_a_view_past_the_reach_can_miss_what_the_walker_sees():
    """The reach is not smaller than it need be, nor larger: one step past it, a view may lack
    items the walker's own range holds (those the look never had)."""
    r = ranges()
    extents = look_extents(r)
    bx, bz = 100.5, 200.5
    edge = Entity("apple", bx + extents.reach + 2.9, Y, bz)        # 7.9 from the body: in the look
    beyond = Entity("bone", bx + extents.reach + 3.4, Y, bz)       # 8.4: out of the look
    look = look_from(bx, bz, r, [edge, beyond])
    assert not look.covers(bx + extents.reach + 0.5, bz)
    assert items_near([edge, beyond], bx + extents.reach + 0.5, bz, extents.item_range) == (edge, beyond)
    assert look.view(bx + extents.reach, Y, bz, 0.0, 1).entities[ITEM_OBS] == (edge,)
