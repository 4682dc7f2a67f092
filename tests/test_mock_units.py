"""Unit tests of the mock's parts that need no server: number formatting, block data, world
generation, mission parsing and collision."""

from __future__ import annotations

import json
from math import floor
import math
import os
import socket
import threading
import time

import pytest
from hypothesis import given, settings, strategies as st

from mock_minecraft.blocks import FULL_CUBE, BlockRegistry, UnknownBlock
from mock_minecraft.commands import java_float as java_float_value
from mock_minecraft.inventory import Inventory, Stack, item_stack
from mock_minecraft.jsonfmt import java_double, java_float, to_float32
from mock_minecraft.mission import Handler, MissionRefused, NotAMission, parse_mission_init
from mock_minecraft.physics import move
from mock_minecraft.player import Player
from mock_minecraft.quits import ReachingPosition
from mock_minecraft.server import MockServer
from mock_minecraft.simulation import Mission, RunOptions
from mock_minecraft.world import VoxelWorld
from mock_minecraft.worldgen import flat_layers
from mock_missions import MissionParts, mission_init, representative_mission


@pytest.fixture(scope="module")
def registry() -> BlockRegistry:
    return BlockRegistry()


@pytest.mark.parametrize("value, text", [(227.0, "227.0"), (0.5, "0.5"), (1e-4, "1.0E-4"),
                                         (-0.0784000015258789, "-0.0784000015258789"),
                                         (12345678.9, "1.23456789E7"), (0.0, "0.0"), (-0.0, "-0.0"),
                                         (-6.068485489073472e-05, "-6.068485489073472E-5"), (9.99e-4, "9.99E-4"),
                                         (-0.00012, "-1.2E-4"), (1e7, "1.0E7"), (1.5e16, "1.5E16"), (1e22, "1.0E22"),
                                         (1.7976931348623157e308, "1.7976931348623157E308")])
def test_doubles_print_as_java_does(value, text):
    assert java_double(value) == text


@pytest.mark.parametrize("value, text", [(20.0, "20.0"), (0.1, "0.1"), (24.0, "24.0"), (1e-5, "1.0E-5"),
                                         (12345678.0, "1.2345678E7"), (-90.0, "-90.0")])
def test_floats_print_as_java_does(value, text):
    assert java_float(to_float32(value)) == text


@pytest.mark.parametrize("text, value", [("1", 1.0), (" 0.5f ", 0.5), ("-2e3D", -2000.0), ("0x1p3", 8.0), (".5", 0.5),
                                         ("1e39", math.inf), ("-1e39", -math.inf), ("-Infinity", -math.inf),
                                         ("0.1", 0.10000000149011612), ("1e-50", 0.0), ("1.", 1.0), ("-007.25", -7.25),
                                         ("123.456", 123.45600128173828), ("1" + "0" * 39, math.inf)])
def test_command_numbers_are_read_as_java_floats(text, value):
    assert java_float_value(text) == value


@pytest.mark.parametrize("text", ["inf", "nan", "1_0", "Infinityf", "", "1 2", "0x10", "-", ".", "1.2.3", "--1", "1-"])
def test_command_numbers_java_would_not_read_are_refused(text):
    with pytest.raises(ValueError):
        java_float_value(text)


def test_float32_rounding_overflows_to_infinity_as_java_does():
    assert to_float32(1e39) == math.inf and to_float32(-1e39) == -math.inf
    assert to_float32(3.4028235e38) == 3.4028234663852886e38
    assert math.isnan(to_float32(math.nan)) and math.isnan(java_float_value("NaN"))


def test_collision_shapes_come_from_minecraft_data(registry):
    states = registry.states
    assert states[registry.state("stone")].boxes == (FULL_CUBE,)
    assert states[registry.state("air")].boxes == ()
    assert states[registry.state("tallgrass")].boxes == ()           # 'empty' in blocks.json
    assert states[registry.state("carpet")].boxes == ((0.0, 0.0, 0.0, 1.0, 0.0625, 1.0),)
    assert states[registry.state("stone_slab")].boxes[0][4] == 0.5
    closed, opened = registry.state("fence_gate", 0), registry.state("fence_gate", 4)
    assert states[closed].boxes[0][4] == 1.5 and states[opened].boxes == ()
    with pytest.raises(UnknownBlock):
        registry.state("no_such_block")
    assert registry.name_of_id(7) == "bedrock" and registry.name_of_id(2) == "grass"


def test_fences_grow_arms_towards_solid_neighbours_and_are_1_5_high(registry):
    world = VoxelWorld(registry, flat_layers(registry, "3;7,2*3,2;1;"))
    world.set(0, 4, 0, registry.state("fence"))
    alone = world.collision_boxes(-1, 4, -1, 2, 6, 2)
    assert alone == [(0.375, 4.0, 0.375, 0.625, 5.5, 0.625)]
    world.set(1, 4, 0, registry.state("stone"))
    joined = world.collision_boxes(-1, 4, -1, 1, 6, 2)
    assert (0.625, 4.0, 0.375, 1.0, 5.5, 0.625) in joined          # the east arm


def test_flat_generator_strings(registry):
    names = lambda s: [registry.states[i].name for i in flat_layers(registry, s)]
    assert names("3;7,2*3,2;1;village") == ["bedrock", "dirt", "dirt", "grass"]
    layers = names("3;7,220*1,5*3,2;3;,biome_1")
    assert len(layers) == 227 and layers[226] == "grass" and layers[1] == "stone"
    assert names("3;minecraft:bedrock,2*minecraft:dirt,minecraft:grass;1;") == ["bedrock", "dirt", "dirt", "grass"]
    assert names("2;7,2x3,2;1;") == ["bedrock", "dirt", "dirt", "grass"]
    assert names("garbage;;") == ["bedrock", "dirt", "dirt", "grass"]     # falls back to the default preset


def test_walls_stop_a_box_and_diagonal_moves_slide(registry):
    world = VoxelWorld(registry, flat_layers(registry, "3;7,2*3,2;1;"))
    for x in range(-3, 4):
        world.set(x, 4, 2, registry.state("stone"))
    box = [0.2, 4.0, 0.2, 0.8, 5.8, 0.8]
    result = move(world, box, 0.5, 0.0, 2.0)
    assert box[5] == 2.0 and result.hit_z and not result.hit_x
    assert box[0] == pytest.approx(0.7)


def test_inventory_stacks_then_uses_the_first_free_slot():
    inv = Inventory()
    assert inv.add(Stack("diamond", 1)) == 1
    assert inv.add(Stack("diamond", 70)) == 70
    assert [(s.name, s.count) for s in inv.slots[:2]] == [("diamond", 64), ("diamond", 7)]
    assert inv.add(item_stack("wool", 1, colour="RED")) == 1 and inv.slots[2].colour == "RED"
    fragment = inv.json_fragment(flat=True)
    assert fragment.startswith('"InventorySlot_0_size":64,"InventorySlot_0_item":"diamond"')
    assert '"InventorySlot_2_colour":"RED"' in fragment and '"InventorySlot_40_item":"air"' in fragment
    assert fragment.endswith('"inventoriesAvailable":[{"name":"inventory","size":41}],"currentItemIndex":0')


@pytest.mark.parametrize("name, colour, variant, reported", [
    ("wool", None, None, ("WHITE", None)), ("wool", "LIGHT_BLUE", None, ("LIGHT_BLUE", None)),
    ("wool", None, "birch", ("WHITE", None)), ("dye", None, None, ("BLACK", None)), ("dye", "RED", None, ("RED", None)),
    ("planks", None, None, (None, "oak")), ("planks", None, "dark_oak", (None, "dark_oak")),
    ("planks", "RED", None, (None, "oak")), ("log2", None, None, (None, "acacia")), ("sapling", None, "birch", (None, "birch")),
    ("stone", None, None, (None, "stone")), ("stone", None, "smooth_diorite", (None, "smooth_diorite")),
    ("red_flower", None, "allium", (None, "allium")), ("wooden_slab", None, "birch", (None, "bottom")),
    ("sand", None, None, (None, None)), ("dirt", None, None, (None, None)), ("diamond", "RED", "birch", (None, None)),
])
def test_colour_and_variant_come_from_the_items_metadata(name, colour, variant, reported):
    stack = item_stack(name, 1, colour, variant)
    assert (stack.colour, stack.variant) == reported


def test_stacks_of_one_item_with_different_metadata_do_not_stack():
    inv = Inventory()
    inv.add(item_stack("wool", 3))
    inv.add(item_stack("wool", 2, colour="RED"))
    inv.add(item_stack("wool", 1, colour="WHITE"))
    assert [(s.count, s.colour) for s in inv.slots[:2]] == [(4, "WHITE"), (2, "RED")] and inv.slots[2] is None


def test_mission_parsing_reads_the_representative_mission():
    spec = parse_mission_init(mission_init(representative_mission()), role=0)
    assert spec.agent.name == "Agent" and spec.agent.video == (32, 24, 3)
    assert spec.agent.placement.y == 4 and spec.ms_per_tick == 50 and spec.start_time == 6000
    assert [h.tag for h in spec.drawing][:1] == ["DrawCuboid"]
    assert [h.tag for h in spec.agent.handlers][:3] == ["ObservationFromFullStats", "ObservationFromNearbyEntities",
                                                        "ObservationFromGrid"]


def test_mission_text_is_all_of_an_elements_text_nodes():
    xml = (representative_mission(MissionParts(ms_per_tick=20))
           .replace("<MsPerTick>20</MsPerTick>", "<MsPerTick>\n <!-- fast --> 2<!-- -->0 \n</MsPerTick>")
           .replace("<Height>24</Height>", "<Height><!--h-->24<!--h--></Height>")
           .replace("<Summary>representative test mission</Summary>", "<Summary>a <!--b--> c</Summary>"))
    spec = parse_mission_init(mission_init(xml), 0)
    assert (spec.ms_per_tick, spec.agent.video, spec.summary) == (20, (32, 24, 3), "a  c")


def test_mission_parsing_refuses_or_rejects():
    with pytest.raises(NotAMission):
        parse_mission_init(b"<not xml", 0)
    with pytest.raises(NotAMission):
        parse_mission_init(b'<Mission xmlns="http://ProjectMalmo.microsoft.com"/>', 0)
    file_world = representative_mission().replace(
        '<FlatWorldGenerator generatorString="3;7,2*3,2;1;village" forceReset="true"/>',
        '<FileWorldGenerator src="/worlds/town"/>')
    with pytest.raises(MissionRefused, match="FileWorldGenerator"):
        parse_mission_init(mission_init(file_world), 0)
    with pytest.raises(MissionRefused, match="schema"):
        parse_mission_init(mission_init(representative_mission().replace("<About>", "<Abuot>")
                                        .replace("</About>", "</Abuot>")), 0)
    with pytest.raises(MissionRefused, match="role 1"):
        parse_mission_init(mission_init(representative_mission(MissionParts())), 1)


def test_a_drawing_that_validated_before_leaves_the_rest_of_the_mission_checked():
    """Missions repeat their town's DrawingDecorator: once it has validated, it is kept as valid
    and later missions validate with it standing in as its first object, and still get Malmo's
    whole answer."""
    from lxml import etree

    import mock_minecraft.mission as mission_module
    town = MissionParts(extra_drawing="".join(f'<DrawBlock x="{x}" y="4" z="3" type="stone"/>' for x in range(9)))
    mission = representative_mission(town)
    first = parse_mission_init(mission_init(mission), 0)
    deco = etree.fromstring(mission_init(mission)).find(f".//{{{mission_module.NS}}}DrawingDecorator")
    assert (os.environ["MALMO_XSD_PATH"], mission_module._digest(deco)) in mission_module._VALID_DRAWINGS
    again = parse_mission_init(mission_init(mission), 0)
    assert again.drawing == first.drawing and len(again.drawing) > 9      # all of it, after validating
    with pytest.raises(MissionRefused, match="Abuot"):
        parse_mission_init(mission_init(mission.replace("<About>", "<Abuot>").replace("</About>", "</Abuot>")), 0)
    with pytest.raises(MissionRefused, match="bogus"):               # a later object of the drawing changed
        parse_mission_init(mission_init(mission.replace('x="8" y="4"', 'x="8" bogus="1" y="4"')), 0)
    with pytest.raises(MissionRefused, match="schema"):              # an object added to it
        parse_mission_init(mission_init(mission.replace(
            '<DrawBlock x="8"', '<DrawBlock x="1" y="4" z="4" type="no_such_block"/><DrawBlock x="8"')), 0)


@pytest.mark.parametrize("value", ["NaN", "inf", "-Infinity"])
def test_without_schemas_a_non_finite_attribute_is_refused(registry, monkeypatch, value):
    monkeypatch.delenv("MALMO_XSD_PATH", raising=False)
    xml = representative_mission(MissionParts(turn_speed=value))
    with pytest.raises(MissionRefused, match="turnSpeedDegs"):
        Mission(parse_mission_init(mission_init(xml), 0), registry, RunOptions())


def test_nearby_entities_update_frequency_and_malmos_key_name_quirk(registry):
    ranges = ('<Range name="every" xrange="3" yrange="1" zrange="3"/>'
              '<Range name="slow" xrange="9" yrange="1" zrange="9" update_frequency="3"/>')
    xml = representative_mission().replace(
        '<Range name="item_obs" xrange="3" yrange="1" zrange="3"/>', ranges)
    mission = Mission(parse_mission_init(mission_init(xml), 0), registry, RunOptions())
    # The tick-0 JSON is Malmo's first call: frequency 1 fires on it, frequency 3 on calls 3, 6, ...
    observations = [mission.observation()] + [mission.step("") for _ in range(6)]
    keys = [[k for k in json.loads(o) if k in ("every", "slow")] for o in observations]
    assert keys == [["every"], ["every"], ["every", "slow"], ["every"], ["every"], ["every", "slow"], ["every"]]

    swapped = representative_mission().replace('<Range name="item_obs" xrange="3" yrange="1" zrange="3"/>',
                                               '<Range name="slow" xrange="9" yrange="1" zrange="9" update_frequency="2"/>'
                                               '<Range name="every" xrange="3" yrange="1" zrange="3"/>')
    mission = Mission(parse_mission_init(mission_init(swapped), 0), registry, RunOptions())
    first = json.loads(mission.observation())
    assert "slow" in first and "every" not in first      # the firing 'every' list is published as 'slow'
    assert len(first["slow"]) == 1                       # ... with 'every''s 3-block contents: the agent only
    second = json.loads(mission.step(""))
    assert "slow" in second and "every" in second


def test_accepted_connections_have_nagle_off():
    server = MockServer("127.0.0.1", 0, RunOptions())
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        with socket.create_connection(("127.0.0.1", server.port), timeout=10):
            deadline = time.monotonic() + 10
            while not server._sessions:
                assert time.monotonic() < deadline, "the connection was never accepted"
                time.sleep(0.01)
            (session,) = list(server._sessions)
            assert session.sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY) != 0
    finally:
        server.request_stop()
        thread.join(10)
        server.stop()
    assert not thread.is_alive()


def test_realtime_paces_each_tick_at_ms_per_tick(registry):
    now = [100.0]
    slept: list[float] = []

    def sleep(seconds: float) -> None:
        slept.append(seconds)
        now[0] += seconds

    xml = representative_mission(MissionParts(ms_per_tick=20))
    mission = Mission(parse_mission_init(mission_init(xml), 0), registry, RunOptions(ticks_per_step=5, realtime=True),
                      clock=lambda: now[0], sleep=sleep)
    mission.step("")
    assert slept == pytest.approx([0.02] * 5)          # one MsPerTick per tick, from the clock it was given
    now[0] += 1.0                                      # the client took a second to answer
    mission.step("")
    assert slept[5:] == pytest.approx([0.02] * 5)      # no catching up on time the world stood still
    plain = Mission(parse_mission_init(mission_init(xml), 0), registry, RunOptions(ticks_per_step=5),
                    clock=lambda: now[0], sleep=sleep)
    plain.step("")
    assert len(slept) == 10                            # without --realtime nothing sleeps


def test_a_world_drawn_once_and_copied_is_the_world_drawn_afresh(registry):
    """Missions with the same world-defining XML share one drawing of the blocks; each gets its
    own copy, and its own items."""
    from mock_minecraft.items import ItemStore
    from mock_minecraft.worldgen import WorldBuilder

    def spec(x):
        parts = MissionParts(placement=(x, 4, 0.5, 0.0, 0.0),
                             extra_drawing='<DrawCuboid x1="2" y1="4" z1="2" x2="6" y2="5" z2="3" type="fence"/>')
        return parse_mission_init(mission_init(representative_mission(parts)), 0)

    a, b = spec(0.5), spec(3.5)
    assert a.world_key == b.world_key and a.world_key is not None
    assert spec(0.5).world_key != parse_mission_init(mission_init(representative_mission()), 0).world_key
    builder = WorldBuilder(registry)
    fresh = builder.build(a.generator, a.drawing, ItemStore("s"))
    first = builder.build(a.generator, a.drawing, ItemStore("s"), a.world_key)
    second_items = ItemStore("t")
    second = builder.build(b.generator, b.drawing, second_items, b.world_key)
    assert fresh.edits == first.edits == second.edits and fresh.layers == second.layers
    assert second_items.count == 3
    first.set(0, 4, 0, registry.state("stone", 0))
    assert first.edits != second.edits                       # copies, not one shared world


def test_replayed_falls_of_drawn_items_are_the_falls_worked_out_tick_by_tick(registry):
    """Copies of a cached drawing replay its items' falls; a mission drawn without the cache
    works each tick out: the observations are the same, tick by tick, while and after they fall."""
    import dataclasses

    drawing = ('<DrawBlock x="2" y="4" z="1" type="stone_slab"/><DrawItem x="2" y="5" z="1" type="apple"/>'
               '<DrawBlock x="3" y="4" z="1" type="fence"/><DrawItem x="3" y="6" z="1" type="apple"/>'
               '<DrawItem x="1" y="9" z="1" type="diamond"/><DrawItem x="1" y="4" z="2" type="apple"/>'
               '<DrawItem x="1" y="4" z="2" type="apple"/>'
               '<DrawItem x="1" y="4" z="4" type="apple"/><DrawItem x="1" y="40" z="4" type="apple"/>'
               # pushed out of the blocks drawn over them: up, or off sideways into other cells
               + "".join(f'<DrawItem x="{x}" y="5" z="{z}" type="{kind}"/><DrawBlock x="{x}" y="5" z="{z}" type="stone"/>'
                         for x, z, kind in ((0, -2, "egg"), (1, -3, "bone"), (0, -4, "egg"), (1, -5, "book"),
                                            (-1, -2, "coal"), (4, -3, "bowl")))
               + '<DrawBlock x="4" y="6" z="-3" type="stone"/>')
    parts = MissionParts(extra_drawing=drawing, ranges=(8, 8, 8))
    spec = parse_mission_init(mission_init(representative_mission(parts)), 0)
    cached = [Mission(spec, registry, RunOptions(), seed="s") for _ in range(2)]    # drawn, then a copy
    plain = Mission(dataclasses.replace(spec, world_key=None), registry, RunOptions(), seed="s")
    apples_at_4 = {}                                    # TotalTime -> the apple stacks over (1, 4, 4)
    for tick in range(60):
        seen = [m.step("") for m in (*cached, plain)]
        assert seen[0] == seen[1] == seen[2], tick
        obs = json.loads(seen[0])
        apples_at_4[obs["TotalTime"]] = [e["quantity"] for e in obs["item_obs"]
                                         if e["name"] == "apple" and (e["x"], e["z"]) == (1.5, 4.5)]
    assert '"quantity":2' in seen[2]                    # the two apples drawn together merged
    assert {e["name"] for e in obs["item_obs"] if floor(e["x"]) < 0} >= {"egg"}  # some popped west, across a cell
    # the apple dropped from y = 40 falls faster than a block a tick and merges with the one at
    # (1, 4, 4) on the tick it lands (it enters a block), not at its 25-tick check (tick 50)
    assert apples_at_4[48] == [1, 1] and apples_at_4[49] == [2]


def test_items_pushed_across_a_cell_border_are_found_there_while_and_after_they_are_replayed(registry):
    """Items pushed out of blocks in the columns x = 0, 1 (the store's cell 0) that pop off
    westwards land in cell -1, where an agent whose item_obs covers cell -1 alone sees them as a
    mission that works every tick out does."""
    import dataclasses

    kinds = ("diamond", "apple", "book", "coal", "bone", "egg", "arrow", "paper", "stick", "sugar", "bowl", "flint")
    drawing = "".join(f'<DrawItem x="{k % 2}" y="5" z="{-1 - k}" type="{kind}"/>'
                      f'<DrawBlock x="{k % 2}" y="5" z="{-1 - k}" type="stone"/>' for k, kind in enumerate(kinds))
    parts = MissionParts(items=[], extra_drawing=drawing, ranges=(3, 8, 3), placement=(-5.5, 4, -1.5, 0.0, 0.0))
    spec = parse_mission_init(mission_init(representative_mission(parts)), 0)
    cached = Mission(spec, registry, RunOptions(), seed="s")
    plain = Mission(dataclasses.replace(spec, world_key=None), registry, RunOptions(), seed="s")
    seen_west = set()
    for tick in range(50):
        a, b = cached.step(""), plain.step("")
        assert a == b, tick
        seen_west |= {e["name"] for e in json.loads(a)["item_obs"] if e["name"] != "Agent"}
    assert seen_west                               # some did pop off west into cell -1


_BLOCK = st.tuples(st.integers(-6, 6), st.integers(0, 7), st.integers(-6, 6))


@settings(max_examples=150, deadline=None)
@given(drawn=st.lists(st.tuples(_BLOCK, st.sampled_from(["stone", "air", "fence", "glass"])), max_size=40),
       later=st.lists(st.tuples(_BLOCK, st.sampled_from(["stone", "air", "planks"])), max_size=6),
       corner=st.tuples(st.integers(-10, 8), st.integers(-2, 6), st.integers(-10, 8)),
       size=st.tuples(st.integers(0, 6), st.integers(0, 3), st.integers(0, 6)))
def test_the_grids_block_table_reads_as_block_by_block_lookups(drawn, later, corner, size):
    """Grid reads boxes of blocks from a dense table over the drawn blocks: the same states, in
    Malmo's order (x, then z, then y), as looking each block up, inside the table or beyond it,
    in a copy, and after blocks change in the original or the copy."""
    registry = BlockRegistry()
    world = VoxelWorld(registry, flat_layers(registry, "3;7,2*3,2;1;"))
    for (x, y, z), name in drawn:
        world.set(x, y, z, registry.state(name, 0))
    (x0, y0, z0), (dx, dy, dz) = corner, size

    def looked_up(w):
        return [w.get(x, y, z) for y in range(y0, y0 + dy + 1) for z in range(z0, z0 + dz + 1)
                for x in range(x0, x0 + dx + 1)]

    def read(w):
        return w.box_states(x0, x0 + dx, y0, y0 + dy, z0, z0 + dz)

    assert read(world) == looked_up(world)
    copy = world.copy()
    assert read(copy) == looked_up(copy)
    for n, ((x, y, z), name) in enumerate(later):
        (copy if n % 2 else world).set(x, y, z, registry.state(name, 0))
        assert read(world) == looked_up(world) and read(copy) == looked_up(copy)


@given(st.integers(0, (1 << 128) - 1))
def test_item_ids_are_the_version_4_uuids_of_the_missions_random_bits(bits):
    import uuid

    from mock_minecraft.items import uuid4_text
    assert uuid4_text(bits) == str(uuid.UUID(int=bits, version=4))


def _player_at(x: float, z: float) -> Player:
    return Player("Agent", x, 4.0, z, 0.0, 0.0)


def test_of_several_markers_a_player_reaches_the_first_listed_wins_and_far_ones_never_do():
    """Markers listed out of x order, two of them overlapping: the first in the document is the
    one reported, wherever it sorts by x; one beyond its tolerance is not reached."""
    def marker(x: float, z: float, tolerance: float, description: str) -> Handler:
        return Handler("Marker", {"x": str(x), "y": "4", "z": str(z), "tolerance": str(tolerance),
                                  "description": description})
    quit_ = ReachingPosition(Handler("AgentQuitFromReachingPosition", {}, (
        marker(40.0, 0.0, 1.0, "far east"), marker(10.5, 0.5, 3.0, "wide"), marker(9.5, 0.5, 1.0, "narrow"),
        marker(-30.0, 0.0, 20.0, "big west"))))

    class At:                       # what check() reads of a mission: its player
        def __init__(self, x: float, z: float):
            self.player = _player_at(x, z)

    assert quit_.check(At(9.5, 0.5)) == "wide"           # both overlap here: the first listed
    assert quit_.check(At(7.0, 0.5)) is None             # 3.5 from "wide", 2.5 from "narrow"
    assert quit_.check(At(-15.0, 0.0)) == "big west"     # 15 from its x, within its 20
    assert quit_.check(At(40.5, 0.0)) == "far east"
    assert quit_.check(At(42.0, 0.0)) is None
