"""One plan run's ``<Mission>``: the world (built town or saved map), the items, the agent.

The document is a pure function of its inputs (byte-identical for identical ones), pretty-printed,
and validated against Malmo's Mission.xsd before it is returned.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import lru_cache

from lxml import etree

from clt_world import World
from clt_world.mission_terms import GROUND_Y
from mission_xml.agent_start import agent_start, start_position
from mission_xml.drawing import draw_cuboid, draw_placed
from mission_xml.handlers import agent_section, mod_settings, server_initial_conditions, server_quits
from mission_xml.palette import load_palette
from mission_xml.placement import item_placements
from mission_xml.settings import MissionSettings, MissionSettingsError
from mission_xml.terrain import authors_terrain
from mission_xml.town_drawing import town_cuboids
from mission_xml.validate import validate_mission
from mission_xml.xmltree import MALMO_NS, child, decimal_text, tag

log = logging.getLogger(__name__)

XML_DECLARATION = b'<?xml version="1.0" encoding="UTF-8"?>\n'


def mission_summary(task: str, map_name: str, seed: int, plan: int | None = None) -> str:
    """The About/Summary line naming the trial (and the plan run) a mission belongs to."""
    text = f"CLT trial: task {task}, map {map_name}, seed {seed}"
    return text if plan is None else f"{text}, plan {plan}"


def build_mission(world: World, cfg: MissionSettings, *, map_name: str, seed: int,
                  agent_at: tuple[float, float] | None = None, summary: str = "", look_around: bool = False) -> str:
    """The mission XML for one plan run on ``map_name`` with the trial's ``seed``.

    ``agent_at`` None starts the agent where a trial's first mission starts
    (:func:`~mission_xml.agent_start.agent_start`); otherwise it is snapped to the nearest free
    maze cell.

    A trial's plan runs differ only in where the agent starts (and the summary), so the rest of
    the document is written and validated once per (map, seed, config) and those two are filled
    in: the same bytes as :func:`write_mission` writes from scratch. ``look_around``: with the
    teleporting agent's wider observation ranges.
    """
    x, z = agent_start(world, seed) if agent_at is None else start_position(world, agent_at)
    summary = summary or f"CLT mission: map {map_name}, seed {seed}"
    template = _template(world, cfg, map_name, seed, look_around)
    return template.fill(summary, x, z)


def write_mission(world: World, cfg: MissionSettings, *, map_name: str, seed: int, x: float, z: float,
                  summary: str, validate: bool = True, look_around: bool = False) -> str:
    """The whole document written from scratch (no cached part), agent at (x, z)."""
    mission = etree.Element(tag("Mission"), nsmap={None: MALMO_NS})
    child(child(mission, "About"), "Summary", summary)
    mod_settings(mission, cfg)
    server = child(mission, "ServerSection")
    server_initial_conditions(server)
    handlers = child(server, "ServerHandlers")
    decorator = _world(handlers, world, cfg, map_name)
    placed = item_placements(world, map_name, seed, cfg.placement)
    for p in placed:
        draw_placed(decorator, p)
    server_quits(handlers, cfg)
    agent_section(mission, cfg, x, z, look_around)
    xml = XML_DECLARATION + etree.tostring(mission, pretty_print=True, encoding="UTF-8")
    if validate:
        validate_mission(xml)
    log.debug("mission for map %s seed %d: %d bytes, %d items", map_name, seed, len(xml), len(placed))
    return xml.decode("utf-8")


@dataclass(frozen=True)
class _Template:
    """A mission document cut around its only per-run parts: the summary text and the agent's x, z."""
    parts: tuple[str, ...]     # before summary, after it up to x, between x and z, after z

    def fill(self, summary: str, x: float, z: float) -> str:
        a, b, c, d = self.parts
        return f"{a}{_text_content(summary)}{b}{decimal_text(x)}{c}{decimal_text(z)}{d}"


_X, _Z = 987654.25, -987654.75    # stand-ins for the agent's x and z (no other number is written so)


@lru_cache(maxsize=16)
def _template(world: World, cfg: MissionSettings, map_name: str, seed: int, look_around: bool) -> _Template:
    """Write the document once with stand-ins, validated with real values in their place (a
    decimal and a string put where a decimal and a string stood keep it valid)."""
    start = agent_start(world, seed)
    doc = write_mission(world, cfg, map_name=map_name, seed=seed, x=_X, z=_Z, summary="summary",
                        validate=False, look_around=look_around)
    summary_at = f"<Summary>{_text_content('summary')}</Summary>"
    placement = f'x="{decimal_text(_X)}" y="{decimal_text(GROUND_Y)}" z="{decimal_text(_Z)}"'
    if doc.count(summary_at) != 1 or doc.count(placement) != 1:
        raise AssertionError("mission template: the summary or the placement is not where it was expected")
    head, tail = doc.split(summary_at)
    middle, rest = tail.split(placement)
    between = f'" y="{decimal_text(GROUND_Y)}" z="'
    template = _Template((head + "<Summary>", "</Summary>" + middle + 'x="', between, '"' + rest))
    validate_mission(template.fill(f"CLT mission: map {map_name}, seed {seed}", *start))
    return template


def _text_content(text: str) -> str:
    """``text`` escaped as lxml writes an element's text (so the filled document is byte-identical)."""
    el = etree.Element("s")
    el.text = text
    return etree.tostring(el, encoding="unicode")[3:-4]


def _world(handlers: etree._Element, world: World, cfg: MissionSettings, map_name: str) -> etree._Element:
    """The world generator and the DrawingDecorator with its scenery: the built town (or none
    on a saved map), then the authors' terrain edits where ``mission.terrain`` asks for them
    (items are added after, as their document drew them)."""
    if cfg.world == "built":
        # forceReset: a fresh world per mission, or Malmo would reuse the last one, items and all
        child(handlers, "FlatWorldGenerator", generatorString=load_palette().generator_string(), forceReset="true")
        scenery = list(town_cuboids(world, map_name))
    else:
        if not cfg.world_file:
            raise MissionSettingsError("mission.world_file: must name the saved town map (FileWorldGenerator src) "
                              "when mission.world is 'file'")
        child(handlers, "FileWorldGenerator", src=cfg.world_file, forceReset="true")
        scenery = []
    if (cfg.terrain or ("authors" if cfg.world == "file" else "none")) == "authors":
        scenery += authors_terrain(world, map_name)
    decorator = child(handlers, "DrawingDecorator")
    for c in scenery:
        draw_cuboid(decorator, c)
    return decorator
