"""The mock's game physics and handlers, observed through the protocol as a client sees them.

Expected figures are Minecraft 1.11.2's, from ../shared/minecraft/PHYSICS.md.
"""

from __future__ import annotations

import math
import re

import pytest

from mock_client import Client, start_mock
from mock_missions import FLOOR_Y, MissionParts, mission_init, representative_mission

NO_WALLS: list = []


@pytest.fixture()
def mock():
    yield from start_mock()


def play(mock, **parts) -> Client:
    client = Client(mock.port)
    client.start(mission_init(representative_mission(MissionParts(**parts))))
    return client


def positions(client: Client, first: str, ticks: int, then: str = "") -> list[dict]:
    """Observations after each of ``ticks`` steps: ``first`` on the first step, ``then`` after."""
    return [client.step(first if i == 0 else then).obs for i in range(ticks)]


def test_walking_ramps_over_6_ticks_and_reaches_4_317_blocks_per_second(mock):
    with play(mock, walls=NO_WALLS) as c:
        z = [0.5] + [o["ZPos"] for o in positions(c, "move 1", 40)]
    steps = [b - a for a, b in zip(z, z[1:])]
    # Malmo's ramp of moveForward after "move 1": 1/6, 4/9, 13/18, ... then 1; vanilla ground physics.
    velocity, motion, expected = 0.0, 0.0, []
    for k in range(1, 8):
        velocity = velocity + (1.0 - velocity) * (k / 6) if k <= 6 else 1.0
        motion = motion * 0.546 + 0.098 * velocity
        expected.append(motion)
    assert steps[:7] == pytest.approx(expected, abs=2e-4)
    assert z[20] - z[0] == pytest.approx(3.68, abs=0.01)          # PHYSICS.md: 3.68 blocks in 20 ticks
    assert steps[-1] * 20 == pytest.approx(4.317, abs=0.002)        # steady walk, blocks per second


def test_continuous_pitch_stops_at_90_degrees(mock):
    with play(mock) as c:
        down = [o["Pitch"] for o in positions(c, "pitch 1", 5, then="pitch 1")]
        up = [o["Pitch"] for o in positions(c, "pitch -1", 9, then="pitch -1")]
    assert down == [24.0, 48.0, 72.0, 90.0, 90.0] and up[-2:] == [-90.0, -90.0]


def test_turning_at_480_degrees_per_second_turns_24_degrees_a_tick(mock):
    with play(mock) as c:
        yaws = [o["Yaw"] for o in positions(c, "turn 1", 5)]
        assert yaws == [24.0, 48.0, 72.0, 96.0, 120.0]
        assert c.step("turn -0.5").obs["Yaw"] == 108.0
        assert c.step("turn 0").obs["Yaw"] == 108.0


def test_numbers_are_written_as_gson_writes_ints_floats_and_doubles(mock):
    with play(mock, items=[(1, FLOOR_Y, 0, "apple")]) as c:
        for _ in range(4):
            c.step("")
        info = c.step("").info
    for raw in ('"DistanceTravelled":0,', '"TimeAlive":5,', '"MobsKilled":0,', '"Life":20.0,', '"Score":0,',
                '"Food":20,', '"Air":300,', '"XPos":0.5,', '"YPos":4.0,', '"ZPos":0.5,', '"Pitch":0.0,',
                '"Yaw":0.0,', '"WorldTime":6000,', '"TotalTime":5', '"life":20.0,', '"motionX":0.0,',
                '"quantity":1,', '"x":1.5,', '"InventorySlot_0_size":0,', '"currentItemIndex":0'):
        assert raw in info, raw
    assert '"IsAlive":true,' in info and '"motionY":-0.0784000015258789,' in info


def test_full_stats_report_all_20_keys_in_malmo_order(mock):
    with play(mock) as c:
        keys = list(c.step("").obs)
    assert keys[:20] == ["DistanceTravelled", "TimeAlive", "MobsKilled", "PlayersKilled", "DamageTaken",
                         "DamageDealt", "Life", "Score", "Food", "XP", "IsAlive", "Air", "Name", "XPos", "YPos",
                         "ZPos", "Pitch", "Yaw", "WorldTime", "TotalTime"]
    assert keys[20:] == ["item_obs", "block_obs"] + [k for k in keys[22:] if k.startswith("Inventory")] + \
        ["inventoriesAvailable", "currentItemIndex"]


def test_walking_into_a_wall_stops_at_the_wall(mock):
    wall = [(-3, FLOOR_Y, 5, 3, FLOOR_Y + 1, 5, "stone")]
    with play(mock, walls=wall) as c:
        last = positions(c, "move 1", 60)[-1]
    assert last["ZPos"] == pytest.approx(5 - 0.3, abs=1e-9) and last["XPos"] == 0.5


def test_walking_at_an_angle_into_a_wall_slides_along_it(mock):
    wall = [(-3, FLOOR_Y, 5, 40, FLOOR_Y + 1, 5, "stone")]
    with play(mock, walls=wall, placement=(0.5, FLOOR_Y, 0.5, -45.0, 0.0)) as c:
        obs = positions(c, "move 1", 80)
    assert all(o["ZPos"] <= 4.7 + 1e-9 for o in obs) and obs[-1]["ZPos"] == pytest.approx(4.7, abs=1e-9)
    slide = obs[-1]["XPos"] - obs[-2]["XPos"]
    assert slide == pytest.approx(0.1526, abs=2e-3)                # 3.05 b/s along the wall


def test_distance_travelled_is_the_path_walked_in_centimetres(mock):
    with play(mock, walls=NO_WALLS) as c:
        obs = positions(c, "move 1", 50) + positions(c, "move 0", 20)
    z = [0.5] + [o["ZPos"] for o in obs]
    per_tick = [int(round((b - a) * 100)) for a, b in zip(z, z[1:])]
    assert obs[-1]["DistanceTravelled"] == sum(per_tick)
    assert obs[-1]["DistanceTravelled"] == pytest.approx((z[-1] - z[0]) * 100, abs=0.5 * len(obs))


def _walked_cm(obs: list[dict], start: tuple[float, float], counts) -> int:
    """Sum of Java's round(100 * horizontal distance) over the ticks ``counts(obs)`` accepts."""
    total, (x0, z0) = 0, start
    for o in obs:
        if counts(o):
            total += int(math.hypot(o["XPos"] - x0, o["ZPos"] - z0) * 100.0 + 0.5)
        x0, z0 = o["XPos"], o["ZPos"]
    return total


def test_distance_travelled_counts_no_airborne_ticks(mock):
    with play(mock, walls=NO_WALLS) as c:
        obs = positions(c, "move 1\njump 1", 40, then="")
    assert sum(o["YPos"] > FLOOR_Y for o in obs) > 20                     # mostly in the air
    on_ground = _walked_cm(obs, (0.5, 0.5), lambda o: o["YPos"] == FLOOR_Y)
    assert obs[-1]["DistanceTravelled"] == on_ground
    assert on_ground < _walked_cm(obs, (0.5, 0.5), lambda o: True) - 100


def test_distance_travelled_is_horizontal_a_step_up_adds_no_height(mock):
    with play(mock, walls=[(-2, FLOOR_Y, 2, 2, FLOOR_Y, 40, "stone_slab")]) as c:
        obs = positions(c, "move 1", 30)
    assert obs[-1]["YPos"] == FLOOR_Y + 0.5                                # stepped up on the way
    assert obs[-1]["DistanceTravelled"] == _walked_cm(obs, (0.5, 0.5), lambda o: True)


def test_distance_travelled_does_not_count_walking_crouched(mock):
    with play(mock, walls=NO_WALLS) as c:
        obs = positions(c, "crouch 1\nmove 1", 40)
        assert obs[-1]["ZPos"] > 2.0 and obs[-1]["DistanceTravelled"] == 0       # vanilla counts it as CROUCH_ONE_CM
        walked = positions(c, "crouch 0", 20)
    assert walked[-1]["DistanceTravelled"] == _walked_cm(walked, (obs[-1]["XPos"], obs[-1]["ZPos"]), lambda o: True) > 0


def test_a_jump_rises_1_2522_and_lands_after_12_ticks(mock):
    with play(mock) as c:
        heights = [o["YPos"] - FLOOR_Y for o in positions(c, "jump 1", 13, then="jump 0")]
    assert heights[:6] == pytest.approx([0.42, 0.7532, 1.0013, 1.1661, 1.2492, 1.2522], abs=1e-4)
    assert heights[10] > 0 and heights[11] == 0.0 and heights[12] == 0.0


def test_a_one_block_ledge_needs_a_jump(mock):
    ledge = [(-3, FLOOR_Y, 3, 3, FLOOR_Y, 40, "stone")]
    with play(mock, walls=ledge) as c:
        walked = positions(c, "move 1", 40)[-1]
    assert (walked["YPos"], walked["ZPos"]) == (FLOOR_Y, pytest.approx(2.7, abs=1e-9))
    with play(mock, walls=ledge) as c:
        positions(c, "move 1\njump 1", 20, then="")
        jumped = positions(c, "jump 0", 20)[-1]
    assert jumped["YPos"] == FLOOR_Y + 1 and jumped["ZPos"] > 3.3


def test_a_half_slab_is_stepped_up_without_jumping(mock):
    with play(mock, walls=[(-2, FLOOR_Y, 3, 2, FLOOR_Y, 40, "stone_slab")]) as c:
        last = positions(c, "move 1", 30)[-1]
    assert last["ZPos"] > 3.5 and last["YPos"] == FLOOR_Y + 0.5


def test_a_bed_is_stepped_up_without_jumping(mock):
    with play(mock, walls=[(-2, FLOOR_Y, 3, 2, FLOOR_Y, 40, "bed")]) as c:
        last = positions(c, "move 1", 30)[-1]
    assert last["ZPos"] > 3.5 and last["YPos"] == FLOOR_Y + 0.5625


@pytest.mark.parametrize("generator, walls, height", [
    ("3;7,2*3,2;1;", [(-2, FLOOR_Y, 3, 2, FLOOR_Y, 40, "enchanting_table")], 0.75),
    # a whole layer of 6-layer snow (0.625 high, metadata 5) with the start area dug out
    ("3;7,2*3,2,78:5;1;", [(-20, FLOOR_Y, -20, 20, FLOOR_Y, 2, "air")], 0.625)])
def test_a_block_higher_than_0_6_is_not_stepped_up(mock, generator, walls, height):
    with play(mock, generator=generator, walls=walls) as c:
        last = positions(c, "move 1", 40)[-1]
    assert (last["YPos"], last["ZPos"]) == (FLOOR_Y, pytest.approx(2.7, abs=1e-9))
    with play(mock, generator=generator, walls=walls, placement=(0.5, FLOOR_Y + 1, 3.5, 0.0, 0.0)) as c:
        assert positions(c, "", 10)[-1]["YPos"] == FLOOR_Y + height        # it is that high


def test_a_move_resolves_y_before_x_falling_past_a_ledge_edge(mock):
    # 0.05 above a 1-high ledge and 0.005 short of its face, the agent walks at it: on the second
    # tick it drops 0.0784 and moves 0.0117. y first: it drops beside the ledge, then x is stopped
    # by the ledge's face, and it falls to the floor. (x first would put it over the ledge, landing on it.)
    ledge = [(1, FLOOR_Y, -3, 3, FLOOR_Y, 3, "stone")]
    with play(mock, walls=ledge, blocks=[], placement=(0.695, FLOOR_Y + 1.05, 0.5, -90.0, 0.0)) as c:
        obs = positions(c, "move 1", 12)
    assert obs[1]["XPos"] == pytest.approx(0.7, abs=1e-9) and obs[1]["YPos"] < FLOOR_Y + 1
    assert (obs[-1]["XPos"], obs[-1]["YPos"]) == (pytest.approx(0.7, abs=1e-9), FLOOR_Y)


def test_a_diagonal_walk_into_an_outside_corner_resolves_x_before_z(mock):
    # Facing yaw -45 the agent moves +x and +z equally; its box corner heads straight for the
    # pillar's corner (both 0.2 away), so one tick crosses both faces. x is resolved first: it goes
    # past the pillar's x face and is stopped by its z face, so it slides along that (-z) face.
    pillar = [(1, FLOOR_Y, 1, 1, FLOOR_Y + 1, 1, "stone")]
    with play(mock, walls=pillar, blocks=[], placement=(0.5, FLOOR_Y, 0.5, -45.0, 0.0)) as c:
        obs = positions(c, "move 1", 30)
    assert obs[-1]["XPos"] > 2.5 and obs[-1]["ZPos"] > 1.5                   # round the corner, then on
    beside = [o for o in obs if 0.7 < o["XPos"] < 2.3]
    assert beside and all(o["ZPos"] == pytest.approx(0.7, abs=1e-9) for o in beside)


def test_strafe_1_moves_right(mock):
    with play(mock, walls=NO_WALLS) as c:
        right = positions(c, "strafe 1", 10)[-1]                            # facing south (+z): right is -x
        assert right["XPos"] < -0.5 and right["ZPos"] == 0.5
    with play(mock, walls=NO_WALLS, placement=(0.5, FLOOR_Y, 0.5, 90.0, 0.0)) as c:
        assert positions(c, "strafe 1", 10)[-1]["ZPos"] < -0.5             # facing west (-x): right is -z


def test_grid_lists_names_x_fastest_then_z_then_y(mock):
    blocks = [(1, FLOOR_Y, 0, "gold_block"), (0, FLOOR_Y, 1, "diamond_block"), (0, FLOOR_Y + 1, 0, "glass")]
    with play(mock, blocks=blocks, grid=(-1, -1, -1, 1, 1, 1)) as c:
        grid = c.step("").obs["block_obs"]
    assert len(grid) == 27 and grid[:9] == ["grass"] * 9
    layer = grid[9:18]                                   # y = feet level, index (z+1)*3 + (x+1)
    assert layer[1 * 3 + 2] == "gold_block" and layer[2 * 3 + 1] == "diamond_block" and layer[4] == "air"
    assert grid[18 + 4] == "glass"


def test_an_absolute_grid_does_not_move_with_the_agent(mock):
    blocks = [(0, FLOOR_Y, 0, "gold_block")]
    grid = '<Grid name="fixed" absoluteCoords="true"><min x="0" y="4" z="0"/><max x="0" y="4" z="1"/></Grid>'
    xml = representative_mission(MissionParts(blocks=blocks, placement=(5.5, FLOOR_Y, 5.5, 0.0, 0.0))).replace(
        '</Grid></ObservationFromGrid>', '</Grid>' + grid + '</ObservationFromGrid>')
    with Client(mock.port) as c:
        c.start(mission_init(xml))
        assert c.step("").obs["fixed"] == ["gold_block", "air"]
        assert c.step("tp -7.5 4 12.5").obs["fixed"] == ["gold_block", "air"]


def test_grid_origin_is_the_floor_of_the_position_at_negative_coordinates(mock):
    blocks = [(0, FLOOR_Y, -1, "gold_block"), (-2, FLOOR_Y, -1, "diamond_block")]
    with play(mock, blocks=blocks, grid=(-1, 0, -1, 1, 0, 1), placement=(-0.5, FLOOR_Y, -0.5, 0.0, 0.0)) as c:
        grid = c.step("").obs["block_obs"]                         # origin (-1, 4, -1), not (0, 4, 0)
    assert grid[1 * 3 + 2] == "gold_block" and grid[1 * 3 + 0] == "diamond_block"
    assert grid.count("air") == 7


def test_an_item_within_3_blocks_is_seen_and_one_4_blocks_away_is_not(mock):
    items = [(2, FLOOR_Y, 0, "diamond"), (0, FLOOR_Y, -4, "apple")]
    with play(mock, items=items, walls=NO_WALLS) as c:
        observations = positions(c, "", 6)
    seen = observations[-1]["item_obs"]
    assert [e["name"] for e in seen] == ["Agent", "diamond"]
    assert observations[0]["item_obs"][1]["id"] == seen[1]["id"]          # stable per entity
    agent, diamond = seen
    assert list(diamond) == ["yaw", "x", "y", "z", "pitch", "id", "motionX", "motionY", "motionZ", "quantity", "name"]
    assert list(agent)[-2:] == ["life", "name"] and agent["life"] == 20.0
    assert (diamond["x"], diamond["y"], diamond["z"], diamond["quantity"]) == (2.5, float(FLOOR_Y), 0.5, 1)
    assert re.fullmatch(r"[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}", diamond["id"])


def test_nearby_entities_range_is_strict_an_item_exactly_at_the_range_is_not_listed(mock):
    items = [(3, FLOOR_Y, 0, "apple"), (-3, FLOOR_Y, 0, "book"), (0, FLOOR_Y, 3, "bread"), (0, FLOOR_Y, -3, "egg"),
             (2, FLOOR_Y, 2, "diamond")]
    with play(mock, items=items, walls=NO_WALLS, ranges=(3, 1, 3)) as c:
        seen = positions(c, "", 6)[-1]["item_obs"]                 # items landed: |dx| or |dz| is exactly 3.0
        assert [e["name"] for e in seen] == ["Agent", "diamond"]
        seen = c.step("tpy 5").obs["item_obs"]                     # |dy| == 1 == yrange: not listed either
        assert [e["name"] for e in seen] == ["Agent"]


def test_item_colour_and_variation_come_from_the_items_metadata_as_malmo_reports_them(mock):
    drawn = ('<DrawItem x="1" y="4" z="0" type="wool"/><DrawItem x="1" y="4" z="1" type="planks"/>'
             '<DrawItem x="-1" y="4" z="0" type="wool" colour="RED"/><DrawItem x="-1" y="4" z="1" type="planks" variant="birch"/>'
             '<DrawItem x="0" y="4" z="-1" type="diamond" colour="RED"/><DrawItem x="0" y="4" z="1" type="dye"/>')
    inventory = ('<Inventory><InventoryObject slot="0" type="wool"/><InventoryObject slot="1" type="log" variant="birch"/>'
                 '<InventoryObject slot="2" type="diamond" colour="RED"/></Inventory>')
    xml = representative_mission(MissionParts(items=[], extra_drawing=drawn)).replace(
        "</AgentStart>", inventory + "</AgentStart>")
    with Client(mock.port) as c:
        c.start(mission_init(xml))
        reply = c.step("")
    seen = {(e["x"], e["z"]): e for e in reply.obs["item_obs"][1:]}
    assert [(k, seen[(1.5, 0.5)].get(k)) for k in ("colour", "variation")] == [("colour", "WHITE"), ("variation", None)]
    assert (seen[(1.5, 1.5)].get("colour"), seen[(1.5, 1.5)]["variation"]) == (None, "oak")
    assert (seen[(-0.5, 0.5)]["colour"], seen[(-0.5, 1.5)]["variation"]) == ("RED", "birch")
    assert "colour" not in seen[(0.5, -0.5)] and seen[(0.5, 1.5)]["colour"] == "BLACK"
    assert '"colour":"WHITE","quantity":1,"name":"wool"' in reply.info            # Malmo's key order
    assert '"variation":"oak","quantity":1,"name":"planks"' in reply.info
    obs = reply.obs
    assert (obs["InventorySlot_0_colour"], obs["InventorySlot_1_variant"]) == ("WHITE", "birch")
    assert "InventorySlot_2_colour" not in obs and obs["InventorySlot_2_item"] == "diamond"


def test_a_drawn_item_falls_from_the_block_centre_to_the_floor(mock):
    with play(mock, items=[(1, FLOOR_Y, 0, "apple")]) as c:
        heights = [o["item_obs"][1]["y"] - FLOOR_Y for o in positions(c, "", 6)]
    assert heights == pytest.approx([0.46, 0.3808, 0.2632, 0.1079, 0.0, 0.0], abs=1e-3)


def test_an_item_touched_is_picked_up_and_leaves_the_world(mock):
    with play(mock, items=[(0, FLOOR_Y, 4, "diamond")], walls=NO_WALLS) as c:
        first = c.step("").obs
        assert [e["name"] for e in first["item_obs"]] == ["Agent"]           # 3.5 away: not yet seen
        obs = positions(c, "move 1", 20)
    seen = next(i for i, o in enumerate(obs) if len(o["item_obs"]) == 2)
    taken = next(i for i, o in enumerate(obs) if o["InventorySlot_0_item"] == "diamond")
    assert seen < taken
    at_pickup = obs[taken]
    assert at_pickup["InventorySlot_0_size"] == 1 and len(at_pickup["item_obs"]) == 1
    assert obs[taken - 1]["InventorySlot_0_item"] == "air" and taken > 10       # the pickup delay is long over
    # Taken on the very tick the player's box grown by 1.0 first reaches the item's box (z from 4.375).
    grown_front = [o["ZPos"] + 0.3 + 1.0 for o in obs]
    assert grown_front[taken] > 4.375 >= grown_front[taken - 1]


def test_an_item_centred_just_across_a_column_border_is_picked_up_by_a_box_reaching_it(mock):
    # Items are filed in 8 x 8 columns by their centre; one thrown to x = 8.05 (column 1) reaches
    # into column 0 by its half-width (box from 7.925), where a grown player box ending at 7.95 meets it.
    def throw(x0: float) -> tuple[Client, float]:
        xml = representative_mission(MissionParts(placement=(x0, FLOOR_Y, 0.5, -90.0, 0.0), walls=NO_WALLS,
                                                  items=[], ranges=(30, 3, 30))).replace(
            "</AgentStart>", '<Inventory><InventoryObject slot="0" type="diamond"/></Inventory></AgentStart>')
        client = Client(mock.port)
        client.start(mission_init(xml), f"border:0:{round(x0 * 1000)}:1")
        client.step("discardCurrentItem\ntpx -10")              # thrown towards +x; the agent steps away
        landed = positions(client, "", 60)[-1]["item_obs"][1]
        return client, landed["x"]

    first, x = throw(0.5)
    first.close()
    second, x = throw(8.05 - (x - 0.5))                          # the same throw, landing at x = 8.05
    with second:
        assert 8.0 < x < 8.0 + 0.125
        reach = 7.95 - 1.3                                        # player box + 1.0 grown: max x = 7.95
        assert second.step(f"tpx {reach}").obs["InventorySlot_0_item"] == "diamond"


@pytest.mark.parametrize("mode, left", [("Creative", ["Agent", "apple"]), ("Survival", ["Agent", "book", "apple"])])
def test_an_item_that_does_not_fit_is_left_in_survival_and_vanishes_in_creative(mock, mode, left):
    full = "".join(f'<InventoryObject slot="{i}" type="stone" quantity="64"/>' for i in range(36))
    xml = representative_mission(MissionParts(mode=mode, items=[(0, FLOOR_Y, 2, "book"), (3, FLOOR_Y, 0, "apple")],
                                              ranges=(5, 2, 5))).replace(
        "</AgentStart>", f"<Inventory>{full}</Inventory></AgentStart>")
    with Client(mock.port) as c:
        c.start(mission_init(xml))
        obs = positions(c, "", 11, then="")[-1]
        assert [e["name"] for e in obs["item_obs"]] == ["Agent", "book", "apple"]
        obs = positions(c, "tpz 2.5", 2)[-1]                       # the book is touched; nothing fits
    assert [e["name"] for e in obs["item_obs"]] == left and obs["InventorySlot_0_item"] == "stone"


def test_items_wait_out_their_pickup_delay_creative_too(mock):
    with play(mock, items=[(0, FLOOR_Y, 0, "book")], mode="Creative") as c:
        obs = positions(c, "", 11)
    assert [o["InventorySlot_0_item"] for o in obs] == ["air"] * 9 + ["book", "book"]


def test_items_despawn_after_6000_ticks(mock):
    with play(mock, items=[(2, FLOOR_Y, 0, "diamond")]) as c:
        for _ in range(5998):
            c.step("")
        assert len(c.step("").obs["item_obs"]) == 2                 # tick 5999
        assert len(c.step("").obs["item_obs"]) == 1                 # tick 6000: gone


def test_server_quit_from_time_up_after_ceil_ms_over_50_ticks(mock):
    with play(mock, time_limit_ms=1025) as c:
        done = [c.step("").done for _ in range(21)]
    assert done == [0] * 20 + [1]
    mock.wait_for_log("mission ended after 21 ticks: time up")


def test_server_quit_from_time_up_counts_50_ms_ticks_whatever_ms_per_tick_is(mock):
    with play(mock, time_limit_ms=1025, ms_per_tick=10) as c:
        done = [c.step("").done for _ in range(21)]
    assert done == [0] * 20 + [1]


def test_a_reward_is_handed_over_once_then_zeroed(mock):
    extra = '<RewardForSendingCommand reward="-1.5"/>'
    with play(mock, extra_handlers=extra) as c:
        rewards = [c.step(cmd).reward for cmd in ("move 1", "move 1", "", "turn 1\nturn 0", "")]
    assert rewards == [-1.5, -1.5, 0.0, -3.0, 0.0]


def test_full_inventory_without_the_flat_attribute_is_flat(mock):
    xml = representative_mission().replace('<ObservationFromFullInventory flat="true"/>', "<ObservationFromFullInventory/>")
    with Client(mock.port) as c:
        c.start(mission_init(xml))
        obs = c.step("").obs
    assert obs["InventorySlot_0_item"] == "air" and obs["InventorySlot_40_size"] == 0 and "inventory" not in obs


def test_agent_quit_from_reaching_position_uses_3d_distance(mock):
    with play(mock, markers=[(0.5, FLOOR_Y + 1.0, 3.5, 0.5)]) as c:
        assert c.step("tp 0.5 4 3.5").done == 0                     # right below it: 1.0 away
    with play(mock, markers=[(0.5, FLOOR_Y, 3.5, 0.5)]) as c:
        assert c.step("tp 0.5 4 2.9").done == 0                     # 0.6 away
        assert c.step("tp 0.5 4 3.0").done == 1                     # 0.5 away: fires (<=)
    mock.wait_for_log("mission ended after 2 ticks: exit")


def test_quit_command_ends_the_mission(mock):
    with play(mock) as c:
        reply = c.step("quit")
        assert (reply.done, reply.sent) == (1, 1)


def test_absolute_moves(mock):
    with play(mock) as c:
        obs = c.step("tp 10.5 4 -3.5\nsetYaw 400\nsetPitch -20").obs
        assert (obs["XPos"], obs["YPos"], obs["ZPos"], obs["Pitch"]) == (10.5, 4.0, -3.5, -20.0)
        assert obs["Yaw"] == 40.0 and obs["item_obs"][0]["yaw"] == 400.0  # server %360; client unwrapped
        assert c.step("tpx 0.1").obs["XPos"] == math.fsum([0.10000000149011612])   # read as a Java float


def test_move_beyond_the_float_range_is_move_1(mock):
    with play(mock, walls=NO_WALLS) as big, play(mock, walls=NO_WALLS) as one:
        assert [o["ZPos"] for o in positions(big, "move 1e39", 10)] == \
            [o["ZPos"] for o in positions(one, "move 1", 10)]
    assert "internal error" not in mock.log_text()


@pytest.mark.parametrize("command", ["tpx 1e39", "tp NaN 4 0", "tp Infinity 4 0", "tpz -Infinity", "setYaw Infinity",
                                     "setYaw NaN", "setPitch -1e39", "move NaN", "strafe NaN", "turn NaN", "pitch NaN"])
def test_non_finite_values_are_ignored_and_the_agent_carries_on(mock, command):
    with play(mock, walls=NO_WALLS) as c:
        obs = c.step(command).obs
        assert (obs["XPos"], obs["YPos"], obs["ZPos"], obs["Yaw"], obs["Pitch"]) == (0.5, FLOOR_Y, 0.5, 0.0, 0.0)
        walked = positions(c, "move 1\nturn 0\npitch 0\nstrafe 0", 10)[-1]
        assert walked["XPos"] == 0.5 and walked["ZPos"] > 1.0 and walked["Yaw"] == 0.0
    mock.wait_for_log(r"ignored \w+ '.*': (NaN|not a finite number)")
    assert "internal error" not in mock.log_text()


def test_set_pitch_is_clamped_to_90_degrees(mock):
    with play(mock) as c:
        obs = c.step("setPitch 120").obs
        assert (obs["Pitch"], obs["item_obs"][0]["pitch"]) == (90.0, 90.0)
        obs = c.step("setPitch -1000").obs
        assert (obs["Pitch"], obs["item_obs"][0]["pitch"]) == (-90.0, -90.0)
        obs = c.step("setPitch 45.5").obs
        assert (obs["Pitch"], obs["item_obs"][0]["pitch"]) == (45.5, 45.5)


def test_discrete_look_beyond_90_degrees_is_clamped_by_the_server(mock):
    with play(mock, movement="<DiscreteMovementCommands/>") as c:
        pitches = [(o["Pitch"], o["item_obs"][0]["pitch"]) for o in positions(c, "look 1", 3, then="look 1")]
        assert pitches == [(45.0, 45.0), (90.0, 90.0), (90.0, 135.0)]      # client: Malmo adds 45 unclamped
        assert c.step("look -1\nlook -1\nlook -1\nlook -1\nlook -1\nlook -1").obs["Pitch"] == -90.0


def test_discrete_moves(mock):
    with play(mock, movement="<DiscreteMovementCommands/>") as c:
        obs = c.step("movesouth 1").obs
        assert (obs["XPos"], obs["ZPos"], obs["DistanceTravelled"]) == (0.5, 1.5, 100)
        obs = c.step("turn 1\nmove 1").obs                          # yaw 90 faces -x
        assert (obs["Yaw"], obs["XPos"], obs["ZPos"]) == (90.0, -0.5, 1.5)


def test_inventory_commands(mock):
    with play(mock, items=[(0, FLOOR_Y, 0, "diamond")], ranges=(5, 2, 5)) as c:
        positions(c, "", 12)
        obs = c.step("swapInventoryItems 0 5\nhotbar.6 1\nhotbar.6 0").obs
        assert obs["InventorySlot_5_item"] == "diamond" and obs["currentItemIndex"] == 5
        obs = c.step("discardCurrentItem").obs
        assert obs["InventorySlot_5_item"] == "air"
        landed = positions(c, "", 40)[-1]                 # thrown 0.3 b/tick ahead (+z), it lands
        diamond = landed["item_obs"][1]
        assert (diamond["name"], diamond["y"]) == ("diamond", float(FLOOR_Y)) and 3 < diamond["z"] < 4.5
        walked = positions(c, "move 1", 20)
        assert walked[-1]["InventorySlot_0_item"] == "diamond" and len(walked[-1]["item_obs"]) == 1


@pytest.fixture()
def lagging_mock():
    yield from start_mock("--lag", "3")


def test_lag_returns_observations_n_ticks_old(lagging_mock):
    with play(lagging_mock) as c:
        times = [o["TotalTime"] for o in positions(c, "", 8)]
    assert times == [0, 0, 0, 1, 2, 3, 4, 5]


def test_lag_delays_the_server_side_keys_only_nearby_entities_are_current(lagging_mock):
    with play(lagging_mock, items=[(6, FLOOR_Y, 0, "apple")], walls=NO_WALLS) as c:
        c.quit()
        first = c.step("").obs                                     # the tick-0 JSON
        assert list(first)[20:22] == ["item_obs", "block_obs"]
    with play(lagging_mock, items=[(6, FLOOR_Y, 0, "apple")], walls=NO_WALLS) as c:
        obs = positions(c, "tpx 5.5", 4)
    assert [o["XPos"] for o in obs] == [0.5, 0.5, 0.5, 5.5]        # FullStats: 3 ticks late
    assert [o["item_obs"][0]["x"] for o in obs] == [5.5] * 4       # NearbyEntities: now
    assert [len(o["item_obs"]) for o in obs] == [2] * 4            # ... and sees the apple at once
    assert obs[0]["block_obs"] == obs[2]["block_obs"] and obs[0]["InventorySlot_0_item"] == "air"


@pytest.fixture()
def coarse_mock():
    yield from start_mock("--ticks-per-step", "5")


def test_ticks_per_step(coarse_mock):
    with play(coarse_mock) as c:
        assert [o["TotalTime"] for o in positions(c, "turn 1", 3)] == [5, 10, 15]
        assert c.step("").obs["Yaw"] == 480.0 % 360


def test_crouching_walks_at_1_3_blocks_per_second_and_does_not_walk_off_an_edge(mock):
    platform = [(-3, FLOOR_Y, -3, 3, FLOOR_Y, 5, "stone")]             # top at FLOOR_Y + 1, edge z=6
    start = (0.5, FLOOR_Y + 1, 0.5, 0.0, 0.0)
    with play(mock, walls=platform, placement=start) as c:
        obs = positions(c, "crouch 1\nmove 1", 100)
    assert (obs[40]["ZPos"] - obs[39]["ZPos"]) * 20 == pytest.approx(1.295, abs=0.01)
    assert all(o["YPos"] == FLOOR_Y + 1 for o in obs) and 5.9 < obs[-1]["ZPos"] < 6.3
    with play(mock, walls=platform, placement=start) as c:
        assert positions(c, "move 1", 60)[-1]["YPos"] == FLOOR_Y          # upright, it falls off


def test_like_items_at_one_spot_merge_into_one_stack_at_25_ticks(mock):
    items = [(2, FLOOR_Y, 0, "apple"), (2, FLOOR_Y, 0, "apple"), (2, FLOOR_Y, 0, "book"), (3, FLOOR_Y, 0, "apple")]
    with play(mock, items=items, ranges=(5, 1, 5)) as c:
        obs = positions(c, "", 25)
    before = [(e["name"], e["quantity"]) for e in obs[23]["item_obs"][1:]]
    after = [(e["name"], e["quantity"]) for e in obs[24]["item_obs"][1:]]
    assert before == [("apple", 1), ("apple", 1), ("book", 1), ("apple", 1)]
    assert after == [("apple", 2), ("book", 1), ("apple", 1)]         # 0.5 reach: the next block stays


@pytest.fixture()
def realtime_mock():
    yield from start_mock("--realtime", "--ticks-per-step", "5")


def test_realtime_runs_the_ticks_of_a_step(realtime_mock):
    with play(realtime_mock, ms_per_tick=20) as c:
        obs = c.step("").obs
    assert obs["TotalTime"] == 5                      # --ticks-per-step 5, paced or not
    realtime_mock.wait_for_log("realtime")
