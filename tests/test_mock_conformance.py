"""Malmo's own Python client (malmoenv 0.0.8, unchanged) against the mock.

Each mission goes through init, two reset/step episodes and close. To cover another mission
(e.g. one of mission_xml's generated missions), add one line to MISSIONS.
"""

from __future__ import annotations

import json
import os
import random
import warnings
from pathlib import Path

import pytest
from lxml import etree

from mock_client import start_mock
from mock_missions import representative_mission

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import malmoenv

MALMO_MISSIONS = Path(__file__).resolve().parents[2] / "shared" / "malmo" / "missions"

def generated_mission(map_name: str, seed: int) -> str:
    """A plan run's mission exactly as mission_xml generates it."""
    from clt_world import load_world
    from harness.config import MissionConfig
    from mission_xml import build_mission

    world = load_world(os.environ["CLT_DATA"])   # conftest.py sets it (../shared by default)
    return build_mission(world, MissionConfig(), map_name=map_name, seed=seed)


MISSIONS = {
    "cliffwalking": lambda: (MALMO_MISSIONS / "cliffwalking.xml").read_text(),
    "defaultflatworld": lambda: (MALMO_MISSIONS / "defaultflatworld.xml").read_text(),
    "representative": representative_mission,
    "generated-low": lambda: generated_mission("low", 1),
    "generated-high": lambda: generated_mission("high", 7),
}


FULL_STATS = ["DistanceTravelled", "TimeAlive", "MobsKilled", "PlayersKilled", "DamageTaken", "DamageDealt", "Life",
              "Score", "Food", "XP", "IsAlive", "Air", "Name", "XPos", "YPos", "ZPos", "Pitch", "Yaw", "WorldTime",
              "TotalTime"]


def expected_keys(mission_xml: str) -> set[str]:
    """The JSON keys role 0's observation producers write on every tick."""
    q = "{http://ProjectMalmo.microsoft.com}"
    handlers = etree.fromstring(mission_xml.encode()).find(f"{q}AgentSection/{q}AgentHandlers")
    keys: set[str] = set()
    for producer in handlers:
        tag = producer.tag[len(q):] if isinstance(producer.tag, str) else ""
        if tag == "ObservationFromFullStats":
            keys.update(FULL_STATS)
        elif tag == "ObservationFromNearbyEntities":
            keys.update(r.get("name") for r in producer.iter(f"{q}Range") if r.get("update_frequency", "1") == "1")
        elif tag == "ObservationFromGrid":
            keys.update(g.get("name") for g in producer.iter(f"{q}Grid"))
        elif tag == "ObservationFromFullInventory":
            flat = producer.get("flat", "true") in ("true", "1")
            keys.update({"InventorySlot_0_item" if flat else "inventory", "inventoriesAvailable", "currentItemIndex"})
    return keys


@pytest.fixture()
def mock():
    yield from start_mock()


@pytest.mark.parametrize("name", sorted(MISSIONS))
def test_malmoenv_runs_the_mission(mock, name):
    random.seed(0)
    xml = MISSIONS[name]()
    wanted = expected_keys(xml)
    assert "XPos" in wanted
    env = malmoenv.make()
    env.init(xml, mock.port, exp_uid=f"conformance-{name}")
    frame_size = env.width * env.height * env.depth
    try:
        for _ in range(2):                                   # a second reset quits the first episode
            obs = env.reset()
            assert obs.shape == (frame_size,)
            for _ in range(25):
                obs, reward, done, info = env.step(env.action_space.sample())
                assert obs.shape == (frame_size,) and isinstance(reward, float)
                assert info, "a step of a running mission answered without its observation JSON"
                missing = wanted - set(json.loads(info))
                assert not missing, f"the JSON lacks {sorted(missing)}"
                if done:
                    break
    finally:
        env.close()
    mock.wait_for_count("mission started", 2)
    assert mock.log_text().count("mission started") == 2


def test_malmoenv_sees_the_cliff_walking_reward_and_quit(mock):
    env = malmoenv.make()
    env.init(MISSIONS["cliffwalking"](), mock.port, exp_uid="cliff")
    try:
        env.reset()
        assert env.action_space[0] == "move 1"
        _, reward, done, info = env.step(0)                   # one step south: over the lava
        assert (reward, done) == (-100.0, True)
        assert json.loads(info)["ZPos"] == 2.5
    finally:
        env.close()
    mock.wait_for_log("mission ended after 1 ticks: drowned_in_lava")
