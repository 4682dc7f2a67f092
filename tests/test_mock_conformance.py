"""Malmo's own Python client (malmoenv 0.0.8, unchanged) against the mock.

Each mission goes through init, two reset/step episodes and close. To cover another mission
(e.g. one of [B]'s generated missions), add one line to MISSIONS.
"""

from __future__ import annotations

import json
import os
import random
import warnings
from pathlib import Path

import pytest

from mock_client import start_mock
from mock_missions import representative_mission

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import malmoenv

MALMO_MISSIONS = Path(__file__).resolve().parents[2] / "shared" / "malmo" / "missions"

def generated_mission(map_name: str, seed: int) -> str:
    """A plan run's mission exactly as the harness generates it ([B])."""
    from harness.config import MissionConfig
    from harness.world import load_world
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


@pytest.fixture()
def mock():
    yield from start_mock()


@pytest.mark.parametrize("name", sorted(MISSIONS))
def test_malmoenv_runs_the_mission(mock, name):
    random.seed(0)
    env = malmoenv.make()
    env.init(MISSIONS[name](), mock.port, exp_uid=f"conformance-{name}")
    frame_size = env.width * env.height * env.depth
    try:
        for _ in range(2):                                   # a second reset quits the first episode
            obs = env.reset()
            assert obs.shape == (frame_size,)
            for _ in range(25):
                obs, reward, done, info = env.step(env.action_space.sample())
                assert obs.shape == (frame_size,) and isinstance(reward, float)
                if info:
                    assert "XPos" in json.loads(info)
                if done:
                    break
    finally:
        env.close()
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
