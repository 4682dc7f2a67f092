"""The fixed parts of every mission: mod settings, server conditions and quits, and the agent.

The agent's handlers: Creative mode; FullStats, NearbyEntities (``item_obs``),
Grid (``block_obs``) and FullInventory observations (Malmo writes them into the JSON in this
order); continuous, absolute (teleport), inventory and quit commands; a small VideoProducer
(MalmoEnv's client reads its size, and ``want_depth`` with no default, so it is always written);
and a quit at the exit markers. The agent is placed on the ground (y = 4; the authors dropped it
from y = 5.5).
"""

from __future__ import annotations

from lxml import etree

from clt_world.mission_terms import (BLOCK_LOOK, BLOCK_OBS, BLOCK_OBS_MAX, BLOCK_OBS_MIN, GROUND_Y, ITEM_LOOK, ITEM_OBS,
                                     ITEM_OBS_RANGE, LOOK_AROUND, LOOK_UP)
from mission_xml.exits import exit_markers
from mission_xml.settings import MissionSettings
from mission_xml.xmltree import child, decimal_text

AGENT_NAME = "Agent"
TURN_SPEED_DEGS = 480  # the authors' turnSpeedDegs (their rotate() assumes 480 degrees per second)
START_TIME = 6000      # noon


def mod_settings(mission: etree._Element, cfg: MissionSettings) -> None:
    child(child(mission, "ModSettings"), "MsPerTick", str(cfg.ms_per_tick))


def server_initial_conditions(server: etree._Element) -> None:
    """Noon for ever, clear weather, no mobs."""
    conditions = child(server, "ServerInitialConditions")
    time = child(conditions, "Time")
    child(time, "StartTime", str(START_TIME))
    child(time, "AllowPassageOfTime", "false")
    child(conditions, "Weather", "clear")
    child(conditions, "AllowSpawning", "false")


def server_quits(handlers: etree._Element, cfg: MissionSettings) -> None:
    child(handlers, "ServerQuitFromTimeUp", timeLimitMs=str(cfg.time_limit_ms))
    child(handlers, "ServerQuitWhenAnyAgentFinishes")


def agent_section(mission: etree._Element, cfg: MissionSettings, x: float, z: float, look_around: bool = False) -> None:
    """The agent: Creative, its observations and commands, the exit markers; ``look_around``
    adds the teleporting agent's wider ranges (``clt_world.mission_terms.LOOK_AROUND``)."""
    section = child(mission, "AgentSection", mode="Creative")
    child(section, "Name", AGENT_NAME)
    start = child(section, "AgentStart")
    child(start, "Placement", x=decimal_text(x), y=decimal_text(GROUND_Y), z=decimal_text(z),
          yaw=decimal_text(cfg.start_yaw))
    handlers = child(section, "AgentHandlers")
    child(handlers, "ObservationFromFullStats")
    nearby = child(handlers, "ObservationFromNearbyEntities")
    xr, yr, zr = ITEM_OBS_RANGE
    child(nearby, "Range", name=ITEM_OBS, xrange=str(xr), yrange=str(yr), zrange=str(zr))
    if look_around:
        child(nearby, "Range", name=ITEM_LOOK, xrange=str(LOOK_AROUND), yrange=str(LOOK_UP), zrange=str(LOOK_AROUND))
    grids = child(handlers, "ObservationFromGrid")
    grid = child(grids, "Grid", name=BLOCK_OBS)
    child(grid, "min", **dict(zip("xyz", map(str, BLOCK_OBS_MIN))))
    child(grid, "max", **dict(zip("xyz", map(str, BLOCK_OBS_MAX))))
    if look_around:
        wide = child(grids, "Grid", name=BLOCK_LOOK)
        child(wide, "min", x=str(-LOOK_AROUND), y=str(BLOCK_OBS_MIN[1]), z=str(-LOOK_AROUND))
        child(wide, "max", x=str(LOOK_AROUND), y=str(BLOCK_OBS_MAX[1]), z=str(LOOK_AROUND))
    child(handlers, "ObservationFromFullInventory")
    child(handlers, "ContinuousMovementCommands", turnSpeedDegs=str(TURN_SPEED_DEGS))
    child(handlers, "AbsoluteMovementCommands")
    child(handlers, "InventoryCommands")
    child(handlers, "MissionQuitCommands")
    video = child(handlers, "VideoProducer", want_depth="false")
    child(video, "Width", str(cfg.video_width))
    child(video, "Height", str(cfg.video_height))
    quit_at = child(handlers, "AgentQuitFromReachingPosition")
    for m in exit_markers():
        child(quit_at, "Marker", x=decimal_text(m.x), y=decimal_text(m.y), z=decimal_text(m.z),
              tolerance=decimal_text(m.tolerance))
