"""One plan run's ``<Mission>``: the world (built town or saved map), the items, the agent.

The document is a pure function of its inputs (byte-identical for identical ones), pretty-printed,
and validated against Malmo's Mission.xsd before it is returned.
"""

from __future__ import annotations

import logging

from lxml import etree

from harness.config import ConfigError, MissionConfig
from harness.world import World
from mission_xml.agent_start import agent_start, start_position
from mission_xml.drawing import draw_cuboid, draw_placed
from mission_xml.handlers import agent_section, mod_settings, server_initial_conditions, server_quits
from mission_xml.palette import load_palette
from mission_xml.placement import item_placements
from mission_xml.terrain import authors_terrain
from mission_xml.town_drawing import town_cuboids
from mission_xml.validate import validate_mission
from mission_xml.xmltree import MALMO_NS, child, tag

log = logging.getLogger(__name__)

XML_DECLARATION = b'<?xml version="1.0" encoding="UTF-8"?>\n'


def mission_summary(task: str, map_name: str, seed: int, plan: int | None = None) -> str:
    """The About/Summary line naming the trial (and the plan run) a mission belongs to."""
    text = f"CLT trial: task {task}, map {map_name}, seed {seed}"
    return text if plan is None else f"{text}, plan {plan}"


def build_mission(world: World, cfg: MissionConfig, *, map_name: str, seed: int,
                  agent_at: tuple[float, float] | None = None, summary: str = "") -> str:
    """The mission XML for one plan run on ``map_name`` with the trial's ``seed``.

    ``agent_at`` None starts the agent where a trial's first mission starts
    (:func:`~mission_xml.agent_start.agent_start`); otherwise it is snapped to the nearest free
    maze cell.
    """
    x, z = agent_start(world, seed) if agent_at is None else start_position(world, agent_at)
    mission = etree.Element(tag("Mission"), nsmap={None: MALMO_NS})
    child(child(mission, "About"), "Summary", summary or f"CLT mission: map {map_name}, seed {seed}")
    mod_settings(mission, cfg)
    server = child(mission, "ServerSection")
    server_initial_conditions(server)
    handlers = child(server, "ServerHandlers")
    decorator = _world(handlers, world, cfg, map_name)
    placed = item_placements(world, map_name, seed, cfg.placement)
    for p in placed:
        draw_placed(decorator, p)
    server_quits(handlers, cfg)
    agent_section(mission, cfg, x, z)
    xml = XML_DECLARATION + etree.tostring(mission, pretty_print=True, encoding="UTF-8")
    validate_mission(xml)
    log.debug("mission for map %s seed %d: %d bytes, %d items", map_name, seed, len(xml), len(placed))
    return xml.decode("utf-8")


def _world(handlers: etree._Element, world: World, cfg: MissionConfig, map_name: str) -> etree._Element:
    """The world generator and the DrawingDecorator with its scenery (items are added after)."""
    if cfg.world == "built":
        # forceReset: a fresh world per mission, or Malmo would reuse the last one, items and all
        child(handlers, "FlatWorldGenerator", generatorString=load_palette().generator_string(), forceReset="true")
        scenery = town_cuboids(world, map_name)
    else:
        if not cfg.world_file:
            raise ConfigError("mission.world_file: must name the saved town map (FileWorldGenerator src) "
                              "when mission.world is 'file'")
        child(handlers, "FileWorldGenerator", src=cfg.world_file, forceReset="true")
        scenery = authors_terrain(world, map_name)
    decorator = child(handlers, "DrawingDecorator")
    for c in scenery:
        draw_cuboid(decorator, c)
    return decorator
