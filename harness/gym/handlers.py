"""What a mission's handlers ask of the game, read once from its XML: the facts the env's spaces,
rewards and episode ends are derived from.

Only the first AgentSection is read (the env is role 0, as the harness's client is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from lxml import etree

from clt_world.files import load_data
from harness.malmo.client import NS, mission_element

SPACES_FILE = "gym_spaces.yaml"
#: Malmo's quit producers count game ticks of 50 ms, whatever MsPerTick is (REFERENCE.md section 6).
MS_PER_GAME_TICK = 50.0


class MissionUnsupported(ValueError):
    """The mission lacks something every MalmoEnv mission needs (a VideoProducer, an agent)."""


@dataclass(frozen=True)
class CommandHandler:
    """One command section of AgentHandlers with its ModifierList (entries as written)."""
    tag: str
    allow: tuple[str, ...] | None = None
    deny: tuple[str, ...] | None = None

    def lets_through(self, verb: str) -> bool:
        """Malmo's check of a lower-cased verb against the list's entries as written (so an entry
        spelt ``setYaw`` never matches)."""
        if self.deny is not None and verb in self.deny:
            return False
        return self.allow is None or verb in self.allow


@dataclass(frozen=True)
class Grid:
    name: str
    shape: tuple[int, int, int]        # (y, z, x) cells: Malmo's order, x fastest


@dataclass(frozen=True)
class Range:
    name: str
    extent: tuple[float, float, float]     # xrange, yrange, zrange: |entity - agent| below each


@dataclass(frozen=True)
class Marker:
    x: float
    y: float
    z: float
    tolerance: float


@dataclass(frozen=True)
class MissionHandlers:
    agent_name: str
    video: tuple[int, int, int]                  # height, width, channels (4 with want_depth)
    commands: tuple[CommandHandler, ...]         # in AgentHandlers order
    full_stats: bool
    grids: tuple[Grid, ...]
    ranges: tuple[Range, ...]
    inventory: bool
    rewards: tuple[str, ...]                     # the RewardFor* handlers, by tag
    time_limit_ticks: int | None                 # the earliest ServerQuitFromTimeUp / AgentQuitFromTimeUp
    quit_markers: tuple[Marker, ...]             # AgentQuitFromReachingPosition
    ms_per_tick: int
    #: the world generator makes a new world for the mission (forceReset), whose TotalTime counts
    #: from 0 at its start: the first observation's TotalTime is the ticks the game ran before it
    new_world: bool = False

    def handler_for(self, verb: str) -> CommandHandler | None:
        """The handler that carries out a command with this verb, as Malmo picks it: the first in
        AgentHandlers order that takes the verb and lets it through."""
        verb = verb.lower()
        known = handler_verbs()
        for handler in self.commands:
            if verb in known.get(handler.tag, ()) and handler.lets_through(verb):
                return handler
        return None


@lru_cache(maxsize=1)
def spaces_data() -> dict[str, Any]:
    """``clt_world/data/gym_spaces.yaml``: the verbs, the continuous and discrete commands, the stats keys."""
    data, _path = load_data(SPACES_FILE, ("verbs", "continuous", "discrete", "full_stats", "inventory_slots",
                                          "max_stack", "seeds"))
    return data


def handler_verbs() -> dict[str, frozenset[str]]:
    return {tag: frozenset(verbs) for tag, verbs in spaces_data()["verbs"].items()}


def _tag(name: str) -> str:
    return f"{{{NS}}}{name}"


def _local(element: etree._Element) -> str:
    return etree.QName(element).localname


def _number(element: etree._Element, name: str, default: float) -> float:
    text = element.get(name)
    return float(text) if text not in (None, "") else default


def _command_handler(element: etree._Element) -> CommandHandler:
    modifiers = element.find(_tag("ModifierList"))
    if modifiers is None:
        return CommandHandler(_local(element))
    listed = tuple((c.text or "").strip() for c in modifiers.iter(_tag("command")))
    if modifiers.get("type", "deny-list") == "allow-list":
        return CommandHandler(_local(element), allow=listed)
    return CommandHandler(_local(element), deny=listed)


def _grid(element: etree._Element) -> Grid:
    low, high = element.find(_tag("min")), element.find(_tag("max"))
    if low is None or high is None:
        raise MissionUnsupported(f"Grid {element.get('name')!r} has no min or max")
    size = [int(float(high.get(a, "0"))) - int(float(low.get(a, "0"))) + 1 for a in "yzx"]
    if min(size) < 1:
        raise MissionUnsupported(f"Grid {element.get('name')!r}: max is below min")
    return Grid(element.get("name", ""), (size[0], size[1], size[2]))


def read_handlers(mission_xml: str) -> MissionHandlers:
    """The handlers of a mission document (a ``<Mission>``, with or without an XML declaration)."""
    mission = mission_element(mission_xml)
    section = mission.find(_tag("AgentSection"))
    if section is None:
        raise MissionUnsupported("the mission has no AgentSection")
    handlers = section.find(_tag("AgentHandlers"))
    children = list(handlers) if handlers is not None else []
    by_tag = {_local(c): c for c in children if isinstance(c.tag, str)}
    video = by_tag.get("VideoProducer")
    if video is None:
        raise MissionUnsupported("the mission has no VideoProducer (MalmoEnv steps on video frames)")
    channels = 4 if video.get("want_depth", "false").strip().lower() in ("true", "1") else 3
    video_size = (int(video.findtext(_tag("Height"), "0")), int(video.findtext(_tag("Width"), "0")), channels)
    known = handler_verbs()
    commands = tuple(_command_handler(c) for c in children if isinstance(c.tag, str) and _local(c) in known)
    grids = tuple(_grid(g) for g in section.iter(_tag("Grid")))
    ranges = tuple(Range(r.get("name", ""), (_number(r, "xrange", 0.0), _number(r, "yrange", 0.0),
                                             _number(r, "zrange", 0.0)))
                   for r in section.iter(_tag("Range")))
    inventory = by_tag.get("ObservationFromFullInventory")
    limits = [_number(q, "timeLimitMs", math.nan) for name in ("ServerQuitFromTimeUp", "AgentQuitFromTimeUp")
              for q in mission.iter(_tag(name))]
    limits = [t for t in limits if t == t]
    markers = tuple(Marker(_number(m, "x", 0.0), _number(m, "y", 0.0), _number(m, "z", 0.0),
                           _number(m, "tolerance", 0.5))
                    for q in section.iter(_tag("AgentQuitFromReachingPosition")) for m in q.iter(_tag("Marker")))
    ms_per_tick = mission.findtext(f"{_tag('ModSettings')}/{_tag('MsPerTick')}")
    return MissionHandlers(
        agent_name=(section.findtext(_tag("Name")) or "").strip(),
        video=video_size, commands=commands,
        full_stats="ObservationFromFullStats" in by_tag, grids=grids, ranges=ranges,
        inventory=inventory is not None,
        rewards=tuple(t for t in by_tag if t.startswith("RewardFor")),
        time_limit_ticks=math.ceil(min(limits) / MS_PER_GAME_TICK) if limits else None,
        quit_markers=markers,
        ms_per_tick=int(ms_per_tick) if ms_per_tick and ms_per_tick.strip().isdigit() else 50,
        new_world=any(g.get("forceReset", "false").strip().lower() in ("true", "1")
                      for name in ("FlatWorldGenerator", "DefaultWorldGenerator", "FileWorldGenerator",
                                   "BiomeGenerator") for g in mission.iter(_tag(name))))
