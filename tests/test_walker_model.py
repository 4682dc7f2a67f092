"""The walker's model against the game: the same ``turn``/``move`` commands, tick by tick, on a real
mock over TCP; positions, yaw and distance walked agree to the last bit, in the open and sliding
along a wall."""

from __future__ import annotations

import random

import pytest

from harness.agent.walker_model import WalkerModel
from mock_client import Client, start_mock
from mock_missions import FLOOR_Y, MissionParts, mission_init, representative_mission


@pytest.fixture(scope="module")
def mock():
    yield from start_mock()


def walk_both(mock, walls, commands, in_the_way=None, token="walker-model:0:1:1"):
    """Send ``commands`` (turn, move; None: unchanged) one tick each to the mock and to the model;
    the observations and the model's states after each tick."""
    parts = MissionParts(walls=walls, blocks=[], items=[])
    with Client(mock.port) as client:
        client.start(mission_init(representative_mission(parts), experiment_uid=token.split(":")[0]), token)
        first = client.step("").obs
        model = WalkerModel.at(first["XPos"], first["ZPos"], first["Yaw"], 480.0)
        seen, states = [], []
        for turn, move in commands:
            lines = ([f"turn {turn:.3f}"] if turn is not None else []) + ([f"move {move:.3f}"] if move is not None else [])
            seen.append(client.step("\n".join(lines)).obs)
            model.command(turn, move)
            model.tick(in_the_way)
            states.append((model.x, model.z, model.reported_yaw, model.walked_cm))
    return seen, states, first["DistanceTravelled"]


def test_the_model_walks_as_the_game_does_in_the_open(mock):
    rng = random.Random(7)
    commands = [(rng.uniform(-1, 1) if t % 7 == 0 else None, rng.uniform(-0.2, 1) if t % 11 == 0 else None)
                for t in range(300)]
    far = [(-60, FLOOR_Y, -60, -60, FLOOR_Y, -60, "stone")]   # a drawing must draw something
    seen, states, cm0 = walk_both(mock, far, commands)
    assert [(o["XPos"], o["ZPos"], o["Yaw"], o["DistanceTravelled"] - cm0) for o in seen] == states
    assert states[-1][3] > 2000                               # it did walk, some 20 blocks


def test_the_model_slides_along_a_wall_it_knows_as_the_game_does(mock):
    wall_z = 4                                                # a stone wall across the way, z = 4..4
    walls = [(-20, FLOOR_Y, wall_z, 20, FLOOR_Y + 2, wall_z, "stone")]

    def in_the_way(x: int, z: int):
        return ((x, z, x + 1.0, z + 1.0),) if z == wall_z and -20 <= x <= 20 else ()

    commands = [(0.5, 1.0)] + [(None, None)] * 3 + [(0.0, None)] + [(None, None)] * 60   # diagonally south-west
    seen, states, cm0 = walk_both(mock, walls, commands, in_the_way, token="walker-wall:0:1:1")
    assert [(o["XPos"], o["ZPos"], o["Yaw"], o["DistanceTravelled"] - cm0) for o in seen] == states
    assert states[-1][1] == pytest.approx(wall_z - 0.3)        # held at the wall's face, sliding west
    assert states[-1][0] < seen[0]["XPos"] - 3
