"""The agent reads its observation ranges from the mission it runs: real missions from mission_xml,
edited where a test needs other ranges, run on a real mock over TCP."""

from __future__ import annotations

import pytest
from lxml import etree

from clt_world.mission_terms import (BLOCK_LOOK, BLOCK_OBS, BLOCK_OBS_MAX, BLOCK_OBS_MIN, ITEM_LOOK, ITEM_OBS,
                                     ITEM_OBS_RANGE, LOOK_AROUND, LOOK_UP, MALMO_NS)
from harness.agent.body import Body
from harness.agent.session import client_for, mission_factory, navigator
from harness.agent.views import MissingLookAround
from harness.config import config_from_mapping
from harness.malmo.client import mission_element
from harness.malmo.mission_ranges import MissingRange, mission_ranges

SEED = 3
START = (111.0, 713.0)        # the crossroads in the middle of the town
NEAR = (111.0, 705.0)         # eight blocks up the street


def config(motion: str = "continuous"):
    return config_from_mapping({"agent": {"motion": motion}, "backend": {"kind": "mock", "start_timeout_s": 30}})


def mission(world, cfg, edit=None) -> str:
    """The trial's mission at START, its XML edited by ``edit(root)`` when given."""
    nav = navigator(world, cfg)
    xml = mission_factory(world, cfg, map_name="high", seed=SEED)(nav.safe_point(*START))
    if edit is None:
        return xml
    root = mission_element(xml)
    edit(root)
    return etree.tostring(root, encoding="unicode")


def grid(root, name: str):
    return next(g for g in root.iter(f"{{{MALMO_NS}}}Grid") if g.get("name") == name)


def narrow_block_obs(root) -> None:
    g = grid(root, BLOCK_OBS)
    for corner, value in (("min", "-2"), ("max", "2")):
        for axis in "xz":
            g.find(f"{{{MALMO_NS}}}{corner}").set(axis, value)


def drop_block_obs(root) -> None:
    producer = grid(root, BLOCK_OBS).getparent()       # ObservationFromGrid, which needs a Grid
    producer.getparent().remove(producer)


def walk(world, address, cfg, xml):
    nav = navigator(world, cfg)
    with client_for(address, cfg) as client:
        body = Body(client, client.start_mission(xml))
        body.wait_for_position()
        return nav.walk_to(body, NEAR), body


def test_the_ranges_are_read_from_the_document(world):
    teleporting = mission_ranges(mission_element(mission(world, config("teleport"))))
    assert teleporting.grids == {BLOCK_OBS: (BLOCK_OBS_MIN, BLOCK_OBS_MAX),
                                 BLOCK_LOOK: ((-LOOK_AROUND, BLOCK_OBS_MIN[1], -LOOK_AROUND),
                                              (LOOK_AROUND, BLOCK_OBS_MAX[1], LOOK_AROUND))}
    assert teleporting.entities == {ITEM_OBS: ITEM_OBS_RANGE, ITEM_LOOK: (LOOK_AROUND, LOOK_UP, LOOK_AROUND)}
    walking = mission_ranges(mission_element(mission(world, config())))
    assert set(walking.grids) == {BLOCK_OBS} and set(walking.entities) == {ITEM_OBS}
    with pytest.raises(MissingRange, match=r"no ObservationFromGrid Grid name='block_look', which the walker reads"):
        walking.grid(BLOCK_LOOK, "the walker")


def test_a_grid_corner_that_is_not_a_number_is_named(world):
    def bad(root):
        grid(root, BLOCK_OBS).find(f"{{{MALMO_NS}}}min").set("x", "wide")

    with pytest.raises(MissingRange, match=r"Grid name='block_obs': <min> .*'wide'.* whole-number"):
        mission_ranges(mission_element(mission(world, config(), bad)))


def test_the_navigator_maps_the_grid_the_mission_gives(world, mock):
    """A 5 x 3 x 5 block_obs (the generator writes 7 x 3 x 7): the block map is cut to it and the
    walk goes on (a map cut to the generator's grid would refuse the observations)."""
    result, body = walk(world, mock, config(), mission(world, config(), narrow_block_obs))
    assert result.outcome == "reached"
    assert (body.block_map.gmin, body.block_map.gmax) == ((-2, -1, -2), (2, 1, 2))
    assert any(body.block_map.seen)        # the columns it saw were taken in


def test_a_mission_without_the_grid_the_navigator_reads_is_refused(world, mock):
    with pytest.raises(MissingRange, match=r"no ObservationFromGrid Grid name='block_obs', which the navigator "
                                           r"reads \(its grids: none\)"):
        walk(world, mock, config(), mission(world, config(), drop_block_obs))


def test_teleporting_needs_the_look_around_of_the_mission(world, mock):
    """A walking agent's mission (no look-around) run in teleport motion."""
    with pytest.raises(MissingLookAround, match=r"Range name='item_look', which teleport motion"):
        walk(world, mock, config("teleport"), mission(world, config()))
