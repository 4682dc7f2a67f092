"""Missions for the mock's tests and benchmark, built the way Malmo missions are written.

``representative_mission`` is a hand-written stand-in for the mission_xml generator's output: a flat
world whose ground top is y=3 (the agent stands at y=4), walls drawn with DrawCuboid, items and
blocks drawn with DrawItem/DrawBlock, a Placement, and the handlers our harness uses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

NS = "http://ProjectMalmo.microsoft.com"
GROUND_TOP = 3          # grass at y=3
FLOOR_Y = GROUND_TOP + 1


@dataclass
class MissionParts:
    """What a test varies; everything else is the representative mission."""
    placement: tuple[float, float, float, float, float] = (0.5, FLOOR_Y, 0.5, 0.0, 0.0)
    walls: list[tuple[int, int, int, int, int, int, str]] = field(default_factory=lambda: [
        (-20, FLOOR_Y, -20, 20, FLOOR_Y + 2, -20, "stone"),      # north wall
        (-20, FLOOR_Y, 20, 20, FLOOR_Y + 2, 20, "stone"),        # south wall
        (-20, FLOOR_Y, -19, -20, FLOOR_Y + 2, 19, "planks"),     # west wall
        (20, FLOOR_Y, -19, 20, FLOOR_Y + 2, 19, "planks"),       # east wall
    ])
    blocks: list[tuple[int, int, int, str]] = field(default_factory=lambda: [
        (10, FLOOR_Y, 10, "crafting_table"), (-10, FLOOR_Y, 10, "furnace")])
    items: list[tuple[int, int, int, str]] = field(default_factory=lambda: [
        (15, FLOOR_Y, 15, "diamond"), (-15, FLOOR_Y, 15, "apple"), (15, FLOOR_Y, -15, "book")])
    time_limit_ms: int = 600000
    markers: list[tuple[float, float, float, float]] = field(default_factory=lambda: [(50.0, FLOOR_Y, 50.0, 5.0)])
    ranges: tuple[float, float, float] = (3, 1, 3)
    grid: tuple[int, int, int, int, int, int] = (-3, -1, -3, 3, 1, 3)
    turn_speed: float = 480
    movement: str = ""          # replaces ContinuousMovementCommands when set
    video: tuple[int, int] = (32, 24)
    generator: str = "3;7,2*3,2;1;village"
    mode: str = "Survival"
    extra_handlers: str = ""
    extra_drawing: str = ""
    ms_per_tick: int = 50


def representative_mission(parts: MissionParts | None = None) -> str:
    """A ``<Mission>`` document (what a client hands ``malmoenv.Env.init``)."""
    p = parts or MissionParts()
    draw = []
    for x1, y1, z1, x2, y2, z2, kind in p.walls:
        draw.append(f'<DrawCuboid x1="{x1}" y1="{y1}" z1="{z1}" x2="{x2}" y2="{y2}" z2="{z2}" type="{kind}"/>')
    for x, y, z, kind in p.blocks:
        draw.append(f'<DrawBlock x="{x}" y="{y}" z="{z}" type="{kind}"/>')
    for x, y, z, kind in p.items:
        draw.append(f'<DrawItem x="{x}" y="{y}" z="{z}" type="{kind}"/>')
    draw.append(p.extra_drawing)
    markers = "".join(f'<Marker x="{x}" y="{y}" z="{z}" tolerance="{t}" description="exit"/>' for x, y, z, t in p.markers)
    x, y, z, yaw, pitch = p.placement
    gx0, gy0, gz0, gx1, gy1, gz1 = p.grid
    xr, yr, zr = p.ranges
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<Mission xmlns="{NS}" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <About><Summary>representative test mission</Summary></About>
  <ModSettings><MsPerTick>{p.ms_per_tick}</MsPerTick></ModSettings>
  <ServerSection>
    <ServerInitialConditions>
      <Time><StartTime>6000</StartTime><AllowPassageOfTime>false</AllowPassageOfTime></Time>
      <Weather>clear</Weather><AllowSpawning>false</AllowSpawning>
    </ServerInitialConditions>
    <ServerHandlers>
      <FlatWorldGenerator generatorString={quoteattr(p.generator)} forceReset="true"/>
      <DrawingDecorator>{"".join(draw)}</DrawingDecorator>
      <ServerQuitFromTimeUp timeLimitMs="{p.time_limit_ms}" description="time up"/>
      <ServerQuitWhenAnyAgentFinishes/>
    </ServerHandlers>
  </ServerSection>
  <AgentSection mode="{p.mode}">
    <Name>Agent</Name>
    <AgentStart><Placement x="{x}" y="{y}" z="{z}" yaw="{yaw}" pitch="{pitch}"/></AgentStart>
    <AgentHandlers>
      <ObservationFromFullStats/>
      <ObservationFromNearbyEntities><Range name="item_obs" xrange="{xr}" yrange="{yr}" zrange="{zr}"/></ObservationFromNearbyEntities>
      <ObservationFromGrid><Grid name="block_obs"><min x="{gx0}" y="{gy0}" z="{gz0}"/><max x="{gx1}" y="{gy1}" z="{gz1}"/></Grid></ObservationFromGrid>
      <ObservationFromFullInventory flat="true"/>
      <VideoProducer want_depth="false"><Width>{p.video[0]}</Width><Height>{p.video[1]}</Height></VideoProducer>
      {p.movement or f'<ContinuousMovementCommands turnSpeedDegs="{p.turn_speed}"/>'}
      <AbsoluteMovementCommands/>
      <MissionQuitCommands/>
      <InventoryCommands/>
      {p.extra_handlers}
      <AgentQuitFromReachingPosition>{markers}</AgentQuitFromReachingPosition>
    </AgentHandlers>
  </AgentSection>
</Mission>"""


def mission_init(mission_xml: str, experiment_uid: str = "test-exp", role: int = 0) -> bytes:
    """Wrap a ``<Mission>`` in a ``<MissionInit>`` as malmoenv's ``Env.init`` does."""
    body = mission_xml[mission_xml.index("<Mission"):]
    return f"""<MissionInit xmlns="{NS}" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" SchemaVersion="" PlatformVersion="0.37.0">
{body}
<ExperimentUID>{experiment_uid}</ExperimentUID>
<ClientRole>{role}</ClientRole>
<ClientAgentConnection>
<ClientIPAddress>127.0.0.1</ClientIPAddress><ClientMissionControlPort>0</ClientMissionControlPort>
<ClientCommandsPort>0</ClientCommandsPort><AgentIPAddress>127.0.0.1</AgentIPAddress>
<AgentMissionControlPort>0</AgentMissionControlPort><AgentVideoPort>0</AgentVideoPort>
<AgentDepthPort>0</AgentDepthPort><AgentLuminancePort>0</AgentLuminancePort>
<AgentObservationsPort>0</AgentObservationsPort><AgentRewardsPort>0</AgentRewardsPort>
<AgentColourMapPort>0</AgentColourMapPort>
</ClientAgentConnection>
</MissionInit>""".encode()
