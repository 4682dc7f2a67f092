"""Mission documents: valid against Malmo's schemas, deterministic, with the handlers a plan run needs."""

from __future__ import annotations

import random
import re
import shutil

import pytest
from mission_xml_parse import NS, drawn_items, find, parse

from clt_world.malmo_types import SchemaPathError, schema_dir
from harness import PROJECT_ROOT
from harness.config import MissionConfig
from mission_xml import (GROUND_Y, MissionInvalid, MissionSettingsError, agent_start, build_mission, exit_markers,
                         item_placements, validate_mission)
from mission_xml.palette import load_palette
from mission_xml.terrain import authors_terrain
from mission_xml.town_drawing import town_cuboids

MAPS = ("low", "medium", "high")
SEEDS = (0, 1, 7)
BUILT = MissionConfig()
FILE = MissionConfig(world="file", world_file="saves/small_town")
MALMO_MISSIONS = sorted((PROJECT_ROOT.parent / "shared" / "malmo" / "missions").glob("*.xml"))


@pytest.fixture(scope="session")
def missions(world):
    """Every map x seed x world mode, plus the authors' placement scheme per map."""
    out = {}
    for m in MAPS:
        for s in SEEDS:
            out[(m, s, "built")] = build_mission(world, BUILT, map_name=m, seed=s)
            out[(m, s, "file")] = build_mission(world, FILE, map_name=m, seed=s)
        out[(m, 0, "one_per_type")] = build_mission(world, MissionConfig(placement="one_per_type"), map_name=m, seed=0)
    return out


def test_every_generated_mission_validates(missions):
    assert len(missions) == len(MAPS) * (2 * len(SEEDS) + 1)
    for key, xml in missions.items():
        validate_mission(xml)
        assert xml.startswith('<?xml version="1.0" encoding="UTF-8"?>\n'
                              '<Mission xmlns="http://ProjectMalmo.microsoft.com">')
        assert "\n    <ServerSection>" not in xml and "\n  <ServerSection>" in xml, f"{key}: not pretty-printed"


@pytest.mark.parametrize("path", MALMO_MISSIONS, ids=lambda p: p.name)
def test_malmos_own_example_missions_validate_unchanged(path):
    validate_mission(path.read_bytes())
    validate_mission(path.read_text(encoding="utf-8"))


def test_there_are_malmo_examples_to_check():
    assert len(MALMO_MISSIONS) >= 2


def _line_of(xml: str, text: str) -> int:
    return xml[: xml.index(text)].count("\n") + 1


def test_a_broken_mission_is_rejected_with_the_schemas_message_and_line(missions):
    xml = missions[("low", 0, "built")]
    bad = xml.replace("<Weather>clear</Weather>", "<Weather>sunny</Weather>")
    with pytest.raises(MissionInvalid) as err:
        validate_mission(bad)
    msg = str(err.value)
    assert f"line {_line_of(bad, '<Weather>sunny')}:" in msg
    assert "The value 'sunny' is not an element of the set" in msg
    assert isinstance(err.value, ValueError)


def test_element_order_and_required_parts_are_checked(missions):
    xml = missions[("medium", 1, "built")]
    no_name = xml.replace("<Name>Agent</Name>", "")
    with pytest.raises(MissionInvalid, match=r"line \d+: .*AgentStart.*This element is not expected.*Name"):
        validate_mission(no_name)
    about, mods = "  <About>\n    <Summary>CLT mission: map medium, seed 1</Summary>\n  </About>\n", \
        "  <ModSettings>\n    <MsPerTick>50</MsPerTick>\n  </ModSettings>\n"
    assert about + mods in xml
    with pytest.raises(MissionInvalid, match=r"line \d+: .*ModSettings.*This element is not expected"):
        validate_mission(xml.replace(about + mods, mods + about))
    unknown_attribute = r"line \d+: .*DrawBlock', attribute 'q': The attribute 'q' is not allowed\. \(and 1 more\)"
    with pytest.raises(MissionInvalid, match=unknown_attribute):
        validate_mission(xml.replace('<DrawBlock x="', '<DrawBlock q="', 1))


def test_malformed_xml_and_other_roots_are_rejected(missions):
    with pytest.raises(MissionInvalid, match=r"not well-formed XML: line 3: Opening and ending tag mismatch: About"):
        validate_mission("<Mission xmlns='http://ProjectMalmo.microsoft.com'>\n<About>\n</Abut></Mission>")
    # Mission.xsd declares other global elements; a lone one is not a mission
    with pytest.raises(MissionInvalid, match=r"root element is .*DrawingDecorator, not .*Mission"):
        validate_mission('<DrawingDecorator xmlns="http://ProjectMalmo.microsoft.com">'
                         '<DrawBlock x="1" y="2" z="3" type="stone"/></DrawingDecorator>')


def test_the_schemas_come_from_MALMO_XSD_PATH(missions, tmp_path, monkeypatch):
    schemas = tmp_path / "Schemas"
    shutil.copytree(schema_dir(), schemas)
    xsd = schemas / "Mission.xsd"
    xsd.write_text(xsd.read_text(encoding="utf-8").replace('<xs:enumeration value="clear"/>', ""), encoding="utf-8")
    xml = missions[("high", 0, "built")]
    monkeypatch.setenv("MALMO_XSD_PATH", str(schemas))
    with pytest.raises(MissionInvalid, match=f"invalid against {re.escape(str(xsd))}: .*'clear' is not an element"):
        validate_mission(xml)
    monkeypatch.setenv("MALMO_XSD_PATH", str(tmp_path / "absent"))    # set, but wrong: refused, not passed over
    with pytest.raises(SchemaPathError, match=f"MALMO_XSD_PATH='{re.escape(str(tmp_path / 'absent'))}': no "
                                              "Mission.xsd there"):
        validate_mission(xml)
    monkeypatch.delenv("MALMO_XSD_PATH")
    validate_mission(xml)  # the default, ../shared/malmo/Schemas
    with pytest.raises(MissionInvalid, match="'clear' is not an element of the set"):
        validate_mission(xml, schema_dir=schemas)


def test_same_inputs_give_the_same_bytes(world, missions):
    item_placements.cache_clear()
    town_cuboids.cache_clear()
    for key in (("low", 0, "built"), ("high", 7, "file")):
        m, s, mode = key
        assert build_mission(world, BUILT if mode == "built" else FILE, map_name=m, seed=s) == missions[key]


def test_another_seed_moves_the_items_and_the_start(missions):
    a = drawn_items(parse(missions[("low", 0, "built")]))
    b = drawn_items(parse(missions[("low", 1, "built")]))
    assert len(a) == len(b)
    moved = sum((p.x, p.z) != (q.x, q.z) for p, q in zip(a, b))
    assert moved > 0.9 * len(a)
    starts = {find(parse(missions[("low", s, "built")]), ".//m:Placement").get("x") for s in SEEDS}
    assert len(starts) == len(SEEDS)


def _handlers(xml: str):
    return find(parse(xml), "m:AgentSection/m:AgentHandlers")


def test_the_agent_and_server_sections_hold_what_the_issue_lists(world):
    cfg = MissionConfig(time_limit_ms=123_000, ms_per_tick=5, start_yaw=-45.0, video_width=40, video_height=30)
    root = parse(build_mission(world, cfg, map_name="low", seed=3, summary="CLT trial: task cake, map low, seed 3"))
    assert find(root, "m:About/m:Summary").text == "CLT trial: task cake, map low, seed 3"
    assert find(root, "m:ModSettings/m:MsPerTick").text == "5"
    assert find(root, ".//m:ServerInitialConditions/m:Time/m:StartTime").text == "6000"
    assert find(root, ".//m:ServerInitialConditions/m:Time/m:AllowPassageOfTime").text == "false"
    assert find(root, ".//m:ServerInitialConditions/m:Weather").text == "clear"
    assert find(root, ".//m:ServerInitialConditions/m:AllowSpawning").text == "false"
    server = [el.tag.split("}")[1] for el in find(root, ".//m:ServerHandlers")]
    assert server == ["FlatWorldGenerator", "DrawingDecorator", "ServerQuitFromTimeUp",
                      "ServerQuitWhenAnyAgentFinishes"]
    assert find(root, ".//m:ServerQuitFromTimeUp").get("timeLimitMs") == "123000"
    section = find(root, "m:AgentSection")
    assert section.get("mode") == "Creative" and find(section, "m:Name").text == "Agent"
    placement = find(section, "m:AgentStart/m:Placement")
    x, z = agent_start(world, 3)
    assert (float(placement.get("x")), float(placement.get("y")), float(placement.get("z"))) == \
        pytest.approx((x, GROUND_Y, z), abs=1e-6)
    assert placement.get("yaw") == "-45"
    handlers = find(section, "m:AgentHandlers")
    assert [el.tag.split("}")[1] for el in handlers] == [
        "ObservationFromFullStats", "ObservationFromNearbyEntities", "ObservationFromGrid",
        "ObservationFromFullInventory", "ContinuousMovementCommands", "AbsoluteMovementCommands",
        "InventoryCommands", "MissionQuitCommands", "VideoProducer", "AgentQuitFromReachingPosition"]
    assert dict(find(handlers, "m:ObservationFromNearbyEntities/m:Range").attrib) == \
        {"name": "item_obs", "xrange": "3", "yrange": "1", "zrange": "3"}
    grid = find(handlers, "m:ObservationFromGrid/m:Grid")
    assert grid.get("name") == "block_obs"
    assert dict(find(grid, "m:min").attrib) == {"x": "-3", "y": "-1", "z": "-3"}
    assert dict(find(grid, "m:max").attrib) == {"x": "3", "y": "1", "z": "3"}
    assert find(handlers, "m:ContinuousMovementCommands").get("turnSpeedDegs") == "480"
    video = find(handlers, "m:VideoProducer")
    assert video.get("want_depth") == "false"
    assert (find(video, "m:Width").text, find(video, "m:Height").text) == ("40", "30")
    markers = [tuple(float(m.get(k)) for k in ("x", "y", "z", "tolerance"))
               for m in handlers.iterfind("m:AgentQuitFromReachingPosition/m:Marker", NS)]
    assert markers == [tuple(m) for m in exit_markers()]


def test_the_nine_exit_markers():
    assert [(m.x, m.z) for m in exit_markers()] == [(0, 620), (0, 710), (50, 595), (50, 790), (120, 595),
                                                  (190, 595), (200, 790), (220, 635), (220, 710)]
    assert {(m.y, m.tolerance) for m in exit_markers()} == {(4, 5)}


def test_the_first_start_is_the_authors_draw_snapped_to_a_free_cell(world):
    for seed in range(20):
        rng = random.Random()
        rng.seed(seed)
        raw = (rng.randint(-7, 229) + 0.5, rng.randint(587, 797) + 0.5)
        x, z = agent_start(world, seed)
        assert world.maze.is_free(world.maze.cell_of(x, z))
        assert (x, z) == world.maze.snap(*raw) or not world.maze.is_free(world.maze.cell_of(*raw))


def test_a_given_start_is_snapped_to_the_nearest_free_cell(world):
    maze = world.maze
    root = parse(build_mission(world, BUILT, map_name="low", seed=0, agent_at=(-6.0, 588.0)))  # the corner wall
    p = find(root, ".//m:Placement")
    x, z = float(p.get("x")), float(p.get("z"))
    assert maze.is_free(maze.cell_of(x, z)) and (x, z) == pytest.approx(maze.centre(maze.nearest_free(-6.0, 588.0)))
    free = maze.centre(tuple(maze.free_cells[100]))
    p = find(parse(build_mission(world, BUILT, map_name="low", seed=0, agent_at=free)), ".//m:Placement")
    assert (float(p.get("x")), float(p.get("z"))) == pytest.approx(free, abs=1e-6)


def test_the_two_world_modes(world, missions):
    built, file = parse(missions[("low", 1, "built")]), parse(missions[("low", 1, "file")])
    gen = find(built, ".//m:FlatWorldGenerator")
    assert gen.get("generatorString") == "3;minecraft:bedrock,2*minecraft:dirt,minecraft:double_stone_slab;1;"
    assert gen.get("generatorString") == load_palette().generator_string()
    assert gen.get("forceReset") == "true" and built.find(".//m:FileWorldGenerator", NS) is None
    src = find(file, ".//m:FileWorldGenerator")
    assert src.get("src") == "saves/small_town" and src.get("forceReset") == "true"
    assert file.find(".//m:FlatWorldGenerator", NS) is None
    n_edits = len(authors_terrain(world, "low"))
    assert len(file.findall(".//m:DrawingDecorator/m:DrawCuboid", NS)) == n_edits
    assert drawn_items(file) == drawn_items(built)  # the same items in both worlds


def test_file_mode_needs_the_world_file(world):
    with pytest.raises(MissionSettingsError, match=r"mission\.world_file: must name the saved town map"):
        build_mission(world, MissionConfig(world="file"), map_name="low", seed=0)


def test_the_ground_is_just_below_the_agents_feet():
    layers = load_palette().layers
    assert GROUND_Y == 4 and sum(n for n, _ in layers) == GROUND_Y  # top layer at y = 3


@pytest.mark.parametrize("placement", ["every_item", "one_per_type"])
def test_a_mission_is_the_same_bytes_with_and_without_the_cached_template(world, placement):
    """build_mission fills a cached, once-validated template; write_mission writes the whole
    document from scratch, as build_mission did before it had a cache."""
    from mission_xml.agent_start import start_position
    from mission_xml.build import write_mission

    cfg = MissionConfig(placement=placement)
    cases = [(0, None, ""), (1, (50.3, 700.7), "CLT trial: task a & <b> \"c\" é, map low, seed 1, plan 3"),
             (1, (200.0, 650.0), "x"), (7, (-3.2, 790.9), "")]
    for map_name in MAPS:
        for seed, at, summary in cases:
            cached = build_mission(world, cfg, map_name=map_name, seed=seed, agent_at=at, summary=summary)
            x, z = agent_start(world, seed) if at is None else start_position(world, at)
            fresh = write_mission(world, cfg, map_name=map_name, seed=seed, x=x, z=z,
                                  summary=summary or f"CLT mission: map {map_name}, seed {seed}")
            assert cached.encode("utf-8") == fresh.encode("utf-8"), (map_name, seed, at)
