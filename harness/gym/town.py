"""The CLT town with a task, as a mission source: each episode's mission is the one a trial's first
plan run gets (``mission_xml.build_mission`` for the episode's map and seed: the same items in the
same places, the agent at the trial's start), with Malmo reward and quit producers for reaching
where the task item lies (``clt_world/data/gym_town.yaml``). ``reset(seed=s)`` is the trial seed ``s``; an
unseeded reset draws one from the env's generator.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from functools import cached_property
from typing import Any

import numpy as np
from lxml import etree

import mission_xml
from clt_world import World, load_world
from clt_world.files import load_data
from harness.config import Config, ConfigError, load_config, unknown_item, with_overrides
from harness.gym.sources import MissionDocument
from harness.malmo.client import NS, mission_element
from harness.registry import MAPS
from mission_xml.build import XML_DECLARATION
from mission_xml.placement import Placed
from mission_xml.xmltree import decimal_text

TOWN_FILE = "gym_town.yaml"
KEPT_DOCUMENTS = 8


class TownTask:
    """Missions of the town on ``map_name`` whose goal is the item ``task`` (a truth.xlsx name).

    ``config``: a harness config (file or :class:`~harness.config.Config`) for the data directory
    and the mission settings; ``time_limit_ms`` replaces its ``mission.time_limit_ms`` (None keeps it).
    """

    def __init__(self, task: str = "cake", map_name: str = "low", config: Config | str | os.PathLike[str] | None = None,
                 time_limit_ms: int | None = 60_000):
        cfg = config if isinstance(config, Config) else (load_config(config) if config is not None else Config())
        if time_limit_ms is not None:
            cfg = with_overrides(cfg, mission={"time_limit_ms": time_limit_ms})
        if map_name not in MAPS:
            raise ConfigError(f"map_name: {MAPS.unknown(map_name)}")
        self.config, self.task, self.map_name = cfg, task, map_name
        problem = unknown_item(task, list(self.world.items))
        if problem:
            raise ConfigError(f"task: {problem}")
        self.rules, _path = load_data(TOWN_FILE, ("reward", "tolerance", "description", "approach"))
        self._documents: dict[int, MissionDocument] = {}     # the last few seeds' (a reset builds one)

    @property
    def name(self) -> str:
        return f"CLT town ({self.map_name} map), task {self.task}"

    @cached_property
    def world(self) -> World:
        return load_world(self.config.clt_dir, self.config.data.verify_checksums)

    def places(self, seed: int) -> list[Placed]:
        """Where the task item lies in the seed's mission."""
        placed = mission_xml.item_placements(self.world, self.map_name, seed, self.config.mission.placement)
        return [p for p in placed if p.name == self.task]

    def document(self, seed: int | None, rng: np.random.Generator | None = None) -> MissionDocument:
        if seed is None:
            seed = int(rng.integers(0, 2**31 - 1)) if rng is not None else 0
        if seed not in self._documents:
            if len(self._documents) >= KEPT_DOCUMENTS:
                del self._documents[next(iter(self._documents))]
            self._documents[seed] = self._document(seed)
        return self._documents[seed]

    def _document(self, seed: int) -> MissionDocument:
        places = self.places(seed)
        if not places:
            raise ConfigError(f"task: {self.task!r} is not drawn on the {self.map_name} map "
                              f"(mission.placement {self.config.mission.placement}, seed {seed})")
        xml = mission_xml.build_mission(self.world, self.config.mission, map_name=self.map_name, seed=seed,
                                        summary=f"{self.name}, seed {seed}")
        return MissionDocument(with_task(xml, places, self.rules), seeded=(f"mission_xml seed {seed}",))


def _markers(parent: etree._Element, places: Iterable[Placed], tolerance: float, **attributes: str) -> None:
    for p in places:
        etree.SubElement(parent, f"{{{NS}}}Marker", x=decimal_text(p.x + 0.5), y=decimal_text(mission_xml.GROUND_Y),
                         z=decimal_text(p.z + 0.5), tolerance=decimal_text(tolerance), **attributes)


def with_task(xml: str, places: list[Placed], rules: dict[str, Any]) -> str:
    """The town mission with the task's reward and quit producers added to its AgentHandlers."""
    mission = mission_element(xml)
    handlers = mission.find(f"{{{NS}}}AgentSection/{{{NS}}}AgentHandlers")
    assert handlers is not None, "mission_xml always writes AgentHandlers"
    reward = etree.SubElement(handlers, f"{{{NS}}}RewardForReachingPosition")
    _markers(reward, places, rules["tolerance"], reward=decimal_text(rules["reward"]), oneshot="true")
    for step in rules["approach"]:
        _markers(reward, places, step["tolerance"], reward=decimal_text(step["reward"]), oneshot="true")
    quits = handlers.find(f"{{{NS}}}AgentQuitFromReachingPosition")
    if quits is None:
        quits = etree.SubElement(handlers, f"{{{NS}}}AgentQuitFromReachingPosition")
    _markers(quits, places, rules["tolerance"], description=str(rules["description"]))
    text = (XML_DECLARATION + etree.tostring(mission, pretty_print=True, encoding="UTF-8")).decode("utf-8")
    mission_xml.validate_mission(text)
    return text


def town_env(task: str = "cake", map_name: str = "low", config: Config | str | os.PathLike[str] | None = None,
             time_limit_ms: int | None = 60_000, **env_kwargs: Any):
    """A :class:`~harness.gym.env.MissionEnv` on the town (``gymnasium.make("CLT-Town-v0", ...)``).
    The backend is the config's unless ``backend`` is given."""
    from harness.gym.env import MissionEnv

    source = TownTask(task, map_name, config, time_limit_ms)
    env_kwargs.setdefault("backend", source.config.backend)
    return MissionEnv(source, **env_kwargs)

