"""Wiring the agent's parts from a config: navigator settings, missions, the MalmoEnv client.

Kept apart from the parts themselves so each of them stays a plain object with plain inputs.
"""

from __future__ import annotations

from collections.abc import Callable

from clt_world import World
from clt_world.mission_terms import GROUND_Y
from harness.agent.controller import ControlGains
from harness.agent.navigation import NavigationSettings, Navigator, Point
from harness.config import Config
from harness.malmo.backends import Address
from harness.malmo.client import MalmoEnvClient
from harness.registry import MOTIONS


def navigation_settings(cfg: Config) -> NavigationSettings:
    from mission_xml.handlers import TURN_SPEED_DEGS

    return NavigationSettings(
        motion=cfg.agent.motion, astar=cfg.agent.astar, waypoint_tolerance=cfg.agent.waypoint_tolerance,
        leg_ticks=search_ticks(cfg), ground_y=float(GROUND_Y),
        gains=ControlGains(turn_speed_degs=float(TURN_SPEED_DEGS)))


def search_ticks(cfg: Config) -> int:
    """The per-location (and per-leg) search budget in game ticks."""
    return int(round(cfg.agent.search_seconds * 20))


def navigator(world: World, cfg: Config) -> Navigator:
    import mission_xml

    return Navigator(world, mission_xml.exit_markers(), navigation_settings(cfg))


def mission_factory(world: World, cfg: Config, *, map_name: str, seed: int,
                    summary: str = "") -> Callable[[Point], str]:
    """``agent_at -> mission XML`` for one trial's world (same map, same seed: same items)."""
    import mission_xml

    look_around = MOTIONS.get(cfg.agent.motion).looks_around   # the wider ranges it cuts its walker's views from

    def build(agent_at: Point) -> str:
        return mission_xml.build_mission(world, cfg.mission, map_name=map_name, seed=seed,
                                         agent_at=agent_at, summary=summary, look_around=look_around)

    return build


def client_for(address: Address, cfg: Config) -> MalmoEnvClient:
    return MalmoEnvClient(address.host, address.port, connect_timeout=cfg.backend.connect_timeout_s,
                          read_timeout=cfg.backend.read_timeout_s, start_timeout=cfg.backend.start_timeout_s)
