"""Observation JSON as Malmo 0.37 writes it, parsed into typed objects."""

from __future__ import annotations

import json

from harness.malmo.observation import parse_observation

SAMPLE = {
    "DistanceTravelled": 1234, "TimeAlive": 40, "MobsKilled": 0, "PlayersKilled": 0, "DamageTaken": 0,
    "DamageDealt": 0, "Life": 20.0, "Score": 0, "Food": 20, "XP": 0, "IsAlive": True, "Air": 300,
    "Name": "Agent", "XPos": 10.5, "YPos": 4.0, "ZPos": -3.25, "Pitch": 0.0, "Yaw": 90.0,
    "WorldTime": 6000, "TotalTime": 140,
    "item_obs": [
        {"yaw": 90.0, "x": 10.5, "y": 4.0, "z": -3.25, "pitch": 0.0, "id": "a-b", "motionX": 0.0,
         "motionY": 0.0, "motionZ": 0.0, "life": 20.0, "name": "Agent"},
        {"yaw": 0.0, "x": 11.5, "y": 4.0, "z": -2.5, "pitch": 0.0, "id": "c-d", "motionX": 0.0,
         "motionY": 0.0, "motionZ": 0.0, "colour": "ORANGE", "quantity": 2, "name": "wool"},
    ],
    "block_obs": ["double_stone_slab"] * 3 + ["air"] * 2,
    "InventorySlot_0_size": 2, "InventorySlot_0_colour": "ORANGE", "InventorySlot_0_item": "wool",
    "InventorySlot_1_size": 0, "InventorySlot_1_item": "air",
    "inventoriesAvailable": [{"name": "inventory", "size": 41}], "currentItemIndex": 0,
}


def test_parse_full_observation():
    obs = parse_observation(json.dumps(SAMPLE), grid_names=("block_obs",), range_names=("item_obs",))
    assert obs.has_position and (obs.x, obs.z, obs.yaw) == (10.5, -3.25, 90.0)
    assert obs.distance_travelled == 1234 and obs.total_time == 140 and obs.name == "Agent"
    items = obs.items_in("item_obs")
    assert [(e.name, e.colour, e.quantity) for e in items] == [("wool", "ORANGE", 2)]  # the agent is left out
    assert obs.grids["block_obs"][0] == "double_stone_slab" and len(obs.grids["block_obs"]) == 5
    assert [(s.index, s.item, s.size, s.colour) for s in obs.held()] == [(0, "wool", 2, "ORANGE")]


def test_stats_may_be_absent_before_the_first_server_reply():
    obs = parse_observation(json.dumps({"item_obs": [], "block_obs": []}), ("block_obs",), ("item_obs",))
    assert not obs.has_position and obs.total_time is None
    assert obs.items_in("item_obs") == () and obs.grids["block_obs"] == ()
    assert not parse_observation("").has_position
