"""The top-down picture is made from the mission XML itself."""

from __future__ import annotations

import pytest

from harness.config import MissionConfig
from harness.report.mission_map import render, top_view
from mission_xml import agent_start, build_mission, item_placements
from mission_xml.palette import load_palette


def test_the_top_view_shows_what_the_xml_draws(world, tmp_path):
    xml = build_mission(world, MissionConfig(), map_name="medium", seed=4)
    view = top_view(xml, world.town.extent)
    palette = load_palette()

    def key_at(x, z):
        return view.keys[view.top[z - view.z0, x - view.x0]]

    assert key_at(-7, 587) == palette.wall.type  # the town's outer wall
    farm = world.town.location("farm")
    floor = palette.floor("farm")
    assert key_at(int(farm.rect.xmin), int(farm.rect.zmin)) == f"{floor.type}:{floor.variant}"
    museum = world.town.location("museum")  # not on the medium map: street ground, carved free
    assert key_at(int(museum.middle[0]), int(museum.middle[1])) == palette.ground.type
    placed = item_placements(world, "medium", 4)
    assert sorted(view.items) == sorted((p.x, p.z) for p in placed if p.draw == "item")
    assert sorted(view.blocks) == sorted((p.x, p.z) for p in placed if p.draw == "block")
    assert view.start == pytest.approx(agent_start(world, 4), abs=1e-6) and len(view.exits) == 9
    png = render(view, world.town.locations("medium"), tmp_path / "map.png", "medium")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
