"""What the replay compares between a recorded and a replayed observation, without a game: the
position within the tolerance, the sightings per range and grid (the agent left out), the
inventory, and how each difference is told."""

from __future__ import annotations

import pytest

from harness.malmo.replay import compare, inventory, position, position_error, sightings

NAMES = (("block_obs",), ("item_obs",))      # (grids, NearbyEntities ranges)


def obs(x=1.0, y=4.0, z=2.0, items=(), blocks=(), slots=()) -> dict:
    out = {"Name": "Agent", "XPos": x, "YPos": y, "ZPos": z, "block_obs": list(blocks),
           "item_obs": [{"name": "Agent", "x": x, "y": y, "z": z}, *({"name": n} for n in items)]}
    for i, (item, size) in enumerate(slots):
        out[f"InventorySlot_{i}_item"], out[f"InventorySlot_{i}_size"] = item, size
    return out


def test_identical_observations_do_not_differ():
    a = obs(items=["apple"], blocks=["stone", "air"], slots=[("apple", 1)])
    assert compare(a, dict(a), NAMES, 0.01) is None


def test_a_position_apart_by_more_than_the_tolerance_differs_and_says_how_far():
    assert position(obs(1.0, 4.0, 2.0)) == (1.0, 4.0, 2.0)
    assert position({"XPos": 1.0, "YPos": 4.0}) is None and position({"XPos": "x", "YPos": 1, "ZPos": 1}) is None
    assert position_error(obs(0.0, 4.0, 0.0), obs(3.0, 4.0, 4.0)) == 5.0
    assert position_error(obs(), {"Name": "Agent"}) == 0.0
    assert compare(obs(x=1.0), obs(x=1.25), NAMES, 0.25) is None          # at the tolerance: the same
    what, recorded, replayed = compare(obs(x=1.0), obs(x=1.5), NAMES, 0.25)
    assert what == "position"
    assert recorded == "(1.000, 4.000, 2.000)" and replayed == "(1.500, 4.000, 2.000), 0.500 blocks apart"


def test_a_position_on_one_side_only_differs():
    no_position = {"Name": "Agent", "block_obs": [], "item_obs": []}
    assert compare(obs(), no_position, NAMES, 1.0) == ("position", "(1.000, 4.000, 2.000)", "none")
    assert compare(no_position, obs(), NAMES, 1.0) == ("position", "none", "(1.000, 4.000, 2.000)")
    assert compare(no_position, dict(no_position), NAMES, 1.0) is None


def test_sightings_are_the_names_per_range_and_grid_without_the_agent():
    seen = sightings(obs(items=["bone", "apple", "apple"], blocks=["stone", "air", "stone"]), NAMES)
    assert seen == {"item_obs": ("apple", "bone"), "block_obs": ("air", "stone")}
    assert sightings({"Name": "Agent"}, NAMES) == {"item_obs": (), "block_obs": ()}


@pytest.mark.parametrize("recorded, replayed, told", [
    (obs(items=["apple"]), obs(), ("sightings", "item_obs has apple", "item_obs has nothing more")),
    (obs(), obs(items=["apple"]), ("sightings", "item_obs has nothing more", "item_obs has apple")),
    (obs(blocks=["stone"]), obs(blocks=["dirt"]), ("sightings", "block_obs has stone", "block_obs has dirt")),
    (obs(slots=[("apple", 2)]), obs(slots=[("apple", 1)]),
     ("inventory", "[('apple', 2)]", "[('apple', 1)]")),
])
def test_each_difference_is_told_as_what_and_both_sides(recorded, replayed, told):
    assert compare(recorded, replayed, NAMES, 0.01) == told


def test_the_inventory_is_its_non_empty_slots_in_order():
    assert inventory(obs(slots=[("apple", 2), ("air", 0), ("bone", 0), ("cake", 1)])) == (("apple", 2), ("cake", 1))
