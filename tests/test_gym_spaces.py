"""harness.gym's mapping from a mission's handlers to spaces, commands and episode ends, without a
game: mission documents in, spaces and command lines out."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium import spaces

from harness.config import ConfigError
from harness.gym.actions import ActionError, ActionMapping
from harness.gym.endings import MissionClock, ending
from harness.gym.handlers import MissionUnsupported, read_handlers
from harness.gym.observations import ObservationMapping
from harness.gym.registry import malmo_missions_dir
from harness.gym.service import backend_config
from harness.gym.sources import pin_seeds
from harness.gym.vocabulary import block_codes, entity_code, item_codes
from harness.malmo.observation import parse_observation
from mock_missions import MissionParts, representative_mission

CLIFF = (malmo_missions_dir() / "cliffwalking.xml").read_text()


def mission(**parts) -> str:
    return representative_mission(MissionParts(**parts))


def test_discrete_movement_with_a_deny_list_offers_every_command_but_the_denied_one():
    handlers = read_handlers(CLIFF)
    mapping = ActionMapping(handlers)
    assert isinstance(mapping.space, spaces.Discrete)
    assert mapping.discrete[0] == ""                          # index 0 sends nothing
    assert "movenorth 1" in mapping.discrete and "turn -1" in mapping.discrete
    assert "attack 1" not in mapping.discrete                  # cliffwalking.xml denies attack
    assert "quit" not in mapping.discrete                      # an agent's own end is not in the default space
    assert mapping.space.n == len(mapping.discrete) == 24
    assert mapping.commands(mapping.discrete.index("movewest 1")) == ["movewest 1"]


def test_continuous_movement_is_a_box_and_sends_a_command_only_when_it_changes():
    handlers = read_handlers(mission(extra_handlers=""))
    mapping = ActionMapping(handlers, commands=["ContinuousMovementCommands"])
    assert mapping.space == spaces.Box(-1.0, 1.0, (8,), np.float32)
    mapping.reset()
    assert mapping.commands(np.zeros(8)) == []                 # Malmo starts every command at 0
    step = np.array([0.5, 0, 0, -1, 1, 0, 0, 0], np.float32)
    assert mapping.commands(step) == ["move 0.5", "turn -1", "jump 1"]
    assert mapping.commands(step) == []                        # held: nothing new to send
    assert mapping.commands(np.array([2, 0, 0, -1, -0.2, 0, 0, 0])) == ["move 1", "jump 0"]


def test_both_kinds_of_handler_make_a_dict_and_a_verb_goes_where_malmo_sends_it():
    town_like = read_handlers(mission())           # Continuous before Inventory: hotbar keys are discrete
    mapping = ActionMapping(town_like)
    assert isinstance(mapping.space, spaces.Dict) and set(mapping.space.spaces) == {"continuous", "discrete"}
    assert mapping.discrete[1:] == tuple(f"hotbar.{i} 1\nhotbar.{i} 0" for i in range(1, 10))
    # Discrete movement first: "move" and "strafe" go to it, so the Box leaves them out
    both = read_handlers(mission(movement='<DiscreteMovementCommands/><ContinuousMovementCommands/>'))
    mapping = ActionMapping(both, commands=["ContinuousMovementCommands", "DiscreteMovementCommands"])
    assert [v.verb for v in mapping.continuous] == ["pitch", "crouch"]
    assert "move 1" in mapping.discrete and "jump 1" in mapping.discrete


def test_an_explicit_action_list_is_checked_against_the_missions_handlers():
    handlers = read_handlers(mission())
    mapping = ActionMapping(handlers, actions=["", "move 1\nturn 0.5", "tp 0.5 4 0.5", "quit"])
    assert mapping.space == spaces.Discrete(4)
    assert mapping.commands(1) == ["move 1", "turn 0.5"]
    assert mapping.quits(mapping.commands(3)) and not mapping.quits(mapping.commands(2))
    with pytest.raises(ActionError, match="'movenorth'"):
        ActionMapping(handlers, actions=["movenorth 1"])          # no DiscreteMovementCommands here
    with pytest.raises(ActionError, match="DiscreteMovementCommands"):
        ActionMapping(handlers, commands=["DiscreteMovementCommands"])


def test_an_allow_list_entry_is_compared_as_written_with_the_lower_cased_verb():
    allow = ('<AbsoluteMovementCommands><ModifierList type="allow-list"><command>setYaw</command>'
             '<command>tp</command></ModifierList></AbsoluteMovementCommands>')
    handlers = read_handlers(mission(movement="<ContinuousMovementCommands/>" + allow).replace(
        "<AbsoluteMovementCommands/>", ""))
    assert handlers.handler_for("tp").tag == "AbsoluteMovementCommands"
    assert handlers.handler_for("setYaw") is None          # Malmo's quirk: "setyaw" is not "setYaw"


def test_observation_space_has_an_entry_per_producer_with_malmos_shapes():
    handlers = read_handlers(mission(grid=(-2, -1, -3, 2, 1, 3), ranges=(4, 2, 5), video=(40, 30)))
    space = ObservationMapping(handlers, max_entities=5).space
    assert set(space.spaces) == {"pov", "stats", "block_obs", "item_obs", "inventory"}
    assert space["pov"].shape == (30, 40, 3) and space["pov"].dtype == np.uint8
    assert space["block_obs"].shape == (3, 7, 5)             # (y, z, x)
    assert space["item_obs"].shape == (5, 6)
    assert space["item_obs"].high[0, 2:5].tolist() == [4, 2, 5]
    assert space["inventory"].shape == (41, 2)
    depth = read_handlers(CLIFF.replace('want_depth="false"', 'want_depth="true"'))
    assert ObservationMapping(depth).space["pov"].shape == (480, 640, 4)


def test_a_grid_named_like_a_reserved_key_is_refused():
    handlers = read_handlers(mission().replace('Grid name="block_obs"', 'Grid name="stats"'))
    with pytest.raises(ValueError, match="'stats'"):
        ObservationMapping(handlers)
    with pytest.raises(MissionUnsupported, match="VideoProducer"):
        read_handlers(CLIFF.replace("VideoProducer", "DepthProducer"))


def test_an_observation_json_becomes_arrays_of_ids():
    handlers = read_handlers(mission(grid=(0, 0, 0, 1, 0, 0), ranges=(5, 2, 5)))
    mapping = ObservationMapping(handlers, max_entities=3)
    mapping.reset()
    text = ('{"XPos": 1.5, "YPos": 4.0, "ZPos": 2.5, "Yaw": 90.0, "IsAlive": true, "TotalTime": 7, "Name": "Agent",'
            '"item_obs": [{"x": 1.5, "y": 4.0, "z": 2.5, "name": "Agent"},'
            ' {"x": 4.5, "y": 4.0, "z": 2.5, "name": "apple", "quantity": 3},'
            ' {"x": 1.5, "y": 4.0, "z": 3.5, "name": "Pig"}],'
            '"block_obs": ["grass", "planks"], "InventorySlot_0_item": "diamond", "InventorySlot_0_size": 2,'
            '"InventorySlot_1_item": "air", "InventorySlot_1_size": 0}')
    frame = bytes(i // (32 * 3) for i in range(32 * 24 * 3))      # row r's bytes are all r
    obs = mapping.convert(parse_observation(text, ("block_obs",), ("item_obs",)), frame, fresh=True)
    assert obs in mapping.space
    stats = dict(zip(mapping.stats_keys, obs["stats"]))
    assert (stats["XPos"], stats["Yaw"], stats["IsAlive"], stats["TotalTime"]) == (1.5, 90.0, 1.0, 7.0)
    assert obs["block_obs"].reshape(-1).tolist() == [block_codes()["grass"], block_codes()["planks"]]
    rows = obs["item_obs"]
    assert rows[0].tolist() == [1, entity_code("Pig"), 0, 0, 1, 1]           # nearest first, the agent left out
    assert rows[1].tolist() == [1, item_codes()["apple"], 3, 0, 0, 3]
    assert rows[2].tolist() == [0] * 6
    assert entity_code("Pig") == 4096 + 90 and entity_code("PigZombie") == 4096 + 57
    assert obs["inventory"][0].tolist() == [item_codes()["diamond"], 2] and obs["inventory"][1].tolist() == [0, 0]
    assert obs["pov"][:, 0, 0].tolist() == list(range(23, -1, -1))          # the bottom-up rows turned over
    # a JSON without FullStats (Malmo's lag): the last stats stay
    later = mapping.convert(parse_observation('{"block_obs": ["air", "air"]}', ("block_obs",)), b"", fresh=True)
    assert later["stats"].tolist() == obs["stats"].tolist() and later["block_obs"].reshape(-1).tolist() == [0, 0]


def test_a_backend_is_mock_host_port_or_a_backend_section():
    assert backend_config("mock").kind == "mock"
    assert backend_config("127.0.0.1:9000").malmo == ("127.0.0.1:9000",)
    assert backend_config({"kind": "mock", "mock_clock": "free"}).mock_clock == "free"
    with pytest.raises(ValueError, match="'localhost'"):
        backend_config("localhost")
    with pytest.raises(ConfigError, match="mock_clock"):
        backend_config({"mock_clock": "fast"})


def test_reset_seed_pins_only_what_the_mission_leaves_to_chance():
    default = ('<DefaultWorldGenerator seed=""/>', '<DefaultWorldGenerator seed="77"/>')
    xml = CLIFF.replace('<FlatWorldGenerator generatorString="3;7,220*1,5*3,2;3;,biome_1"/>', default[0])
    pinned = pin_seeds(xml, 5)
    assert pinned.seeded == ("DefaultWorldGenerator@seed",)
    assert read_seed(pinned.xml) == "5"
    kept = pin_seeds(CLIFF.replace('<FlatWorldGenerator generatorString="3;7,220*1,5*3,2;3;,biome_1"/>', default[1]), 5)
    assert kept.seeded == () and read_seed(kept.xml) == "77"


def read_seed(xml: str) -> str:
    from harness.malmo.client import NS, mission_element

    return mission_element(xml).find(f".//{{{NS}}}DefaultWorldGenerator").get("seed")


@pytest.mark.parametrize("raw, quit_sent, ticks, expected", [
    ('{"XPos": 0.5, "YPos": 4, "ZPos": 0.5, "TotalTime": 40}', True, 40, ("quit", True, False)),
    ('{"XPos": 0.5, "YPos": 4, "ZPos": 0.5, "Life": 0.0, "TotalTime": 10}', False, 10, ("death", True, False)),
    ('{"XPos": 50.2, "YPos": 4, "ZPos": 47.2, "TotalTime": 40}', False, 40, ("position", True, False)),
    ('{"XPos": 0.5, "YPos": 4, "ZPos": 0.5, "TotalTime": 40}', False, 40, ("time limit", False, True)),
    ('{"XPos": 0.5, "YPos": 4, "ZPos": 0.5, "TotalTime": 30}', False, 30, ("agent quit", True, False)),
])
def test_the_reason_a_mission_ended(raw, quit_sent, ticks, expected):
    handlers = read_handlers(mission(time_limit_ms=2000, markers=[(50.5, 4, 50.5, 3.0)]))   # 40 ticks
    clock = MissionClock(handlers, parse_observation('{"TotalTime": 0}'), ticks_per_step=1)
    last = parse_observation(raw)
    clock.step(last)
    assert clock.ticks == ticks
    end = ending(handlers, clock, last, quit_sent=quit_sent, margin=1)
    assert (end.reason, end.terminated, end.truncated) == expected
