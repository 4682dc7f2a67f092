"""The walker's model against the game: the same ``turn``/``move`` commands, tick by tick, on a real
mock over TCP, the model knowing what the walker's block map has seen; positions, yaw and
distance walked agree to the last bit: in the open, sliding along a wall, stepping onto slabs and
carpets and off them (falling), and walking on ice and slime."""

from __future__ import annotations

import random

import numpy as np
import pytest

from harness.agent.local_map import BlockMap
from harness.agent.motion import KnownBlocks
from harness.agent.walker_model import WalkerModel
from mock_client import Client, start_mock
from mock_missions import FLOOR_Y, MissionParts, mission_init, representative_mission

FAR = [(-60, FLOOR_Y, -60, -60, FLOOR_Y, -60, "stone")]   # a drawing must draw something
HALF = 24                                                  # the block map spans -24..23 in x and z


@pytest.fixture(scope="module")
def mock():
    yield from start_mock()


def walk_both(mock, walls, commands, blocks=(), token="walker-model:0:1:1"):
    """Send ``commands`` (turn, move; None: unchanged) one tick each to the mock and to the model,
    whose world is the block map the observations feed; the observations and the model's states
    after each tick."""
    parts = MissionParts(walls=walls, blocks=list(blocks), items=[])
    with Client(mock.port) as client:
        client.start(mission_init(representative_mission(parts), experiment_uid=token.split(":")[0]), token)
        first = client.step("").obs
        gx0, gy0, gz0, gx1, gy1, gz1 = parts.grid
        prior = np.ones((2 * HALF, 2 * HALF), dtype=bool)
        bmap = BlockMap(prior, -HALF, -HALF, np.zeros_like(prior), FLOOR_Y, (gx0, gy0, gz0), (gx1, gy1, gz1))
        bmap.observe(first["XPos"], first["YPos"], first["ZPos"], first["block_obs"])
        world = KnownBlocks(bmap)
        model = WalkerModel.at(first["XPos"], first["YPos"], first["ZPos"], first["Yaw"], 480.0)
        seen, states = [], []
        for turn, move in commands:
            lines = ([f"turn {turn:.3f}"] if turn is not None else []) + ([f"move {move:.3f}"] if move is not None else [])
            obs = client.step("\n".join(lines)).obs
            seen.append(obs)
            model.command(turn, move)
            model.tick(world)
            bmap.observe(model.x, model.y, model.z, obs["block_obs"])      # what the walker sees there
            states.append((model.x, model.y, model.z, model.reported_yaw, model.distance_cm))
    return seen, states, first["DistanceTravelled"]


def as_seen(seen, cm0):
    return [(o["XPos"], o["YPos"], o["ZPos"], o["Yaw"], o["DistanceTravelled"] - cm0) for o in seen]


def test_the_model_walks_as_the_game_does_in_the_open(mock):
    rng = random.Random(7)
    commands = [(rng.uniform(-1, 1) if t % 7 == 0 else None, rng.uniform(-0.2, 1) if t % 11 == 0 else None)
                for t in range(300)]
    seen, states, cm0 = walk_both(mock, FAR, commands)
    assert as_seen(seen, cm0) == states
    assert states[-1][4] > 2000                               # it did walk, some 20 blocks


def test_the_model_slides_along_a_wall_it_knows_as_the_game_does(mock):
    wall_z = 4                                                # a stone wall across the way, z = 4..4
    walls = [(-20, FLOOR_Y, wall_z, 20, FLOOR_Y + 2, wall_z, "stone")]
    commands = [(0.5, 1.0)] + [(None, None)] * 3 + [(0.0, None)] + [(None, None)] * 60   # diagonally south-west
    seen, states, cm0 = walk_both(mock, walls, commands, token="walker-wall:0:1:1")
    assert as_seen(seen, cm0) == states
    assert states[-1][2] == pytest.approx(wall_z - 0.3)        # held at the wall's face, sliding west
    assert states[-1][0] < seen[0]["XPos"] - 3


def test_the_model_steps_onto_slabs_and_carpets_and_falls_off_them_as_the_game_does(mock):
    slabs = [(x, FLOOR_Y, z, "stone_slab") for x in range(-3, 4) for z in (3, 4)]
    pit = [(x, FLOOR_Y - 1, z, "stone_slab") for x in range(-3, 4) for z in (6, 7)]   # slabs set into the floor
    carpets = [(x, FLOOR_Y, 9, "carpet") for x in range(-3, 4)]
    commands = [(0.0, 1.0)] + [(None, None)] * 59 + [(0.0, 0.0)] + [(None, None)] * 10    # south, over them
    seen, states, cm0 = walk_both(mock, FAR, commands, slabs + pit + carpets, token="walker-slab:0:1:1")
    assert as_seen(seen, cm0) == states
    heights = {y for _, y, *_ in states}
    assert {FLOOR_Y + 0.5, FLOOR_Y - 0.5, FLOOR_Y + 0.0625, FLOOR_Y} <= heights   # on slabs, in the pit, on a carpet
    assert any(FLOOR_Y < y < FLOOR_Y + 0.5 for y in heights)          # and falling off the slabs
    assert states[-1][2] > 10


def test_the_model_walks_on_ice_and_slime_as_the_game_does(mock):
    floor = [(x, FLOOR_Y - 1, z, kind) for x in range(-3, 4) for z, kind in ((3, "packed_ice"), (4, "packed_ice"),
                                                                              (5, "ice"), (8, "slime"), (9, "slime"))]
    commands = [(0.0, 1.0)] + [(None, None)] * 40 + [(0.0, 0.0)] + [(None, None)] * 30
    seen, states, cm0 = walk_both(mock, FAR, commands, floor, token="walker-ice:0:1:1")
    assert as_seen(seen, cm0) == states
    plain, _, _ = walk_both(mock, FAR, commands, token="walker-plain:0:1:1")
    assert seen[-1]["ZPos"] != plain[-1]["ZPos"]                   # the ice and slime made a difference
