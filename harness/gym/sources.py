"""Where an env's missions come from: a mission file, a mission XML string, or a source that
writes one per seed (the town with a task, ``harness.gym.town``).

``reset(seed=s)`` hands ``s`` to the source. A fixed document pins the randomness Malmo takes from
the mission (``clt_world/data/gym_spaces.yaml``'s ``seeds``: world generators' blank seeds, decorators'
``random`` seeds) to ``s`` and says which it pinned; everything else Malmo does at random (mobs,
vanilla's item physics, a real client's timing) no mission can seed. ``reset()`` without a seed
leaves a fixed document as it is (a real client keeps its world where the mission lets it); a
source that writes a mission per seed draws one from the env's generator.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
from lxml import etree

from harness.gym.handlers import spaces_data
from harness.malmo.client import NS, mission_element


@dataclass(frozen=True)
class MissionDocument:
    xml: str
    seeded: tuple[str, ...] = ()      # what the seed was written into (element@attribute, element/child)


@runtime_checkable
class MissionSource(Protocol):
    """Writes the mission of an episode. Every seed's mission has the same AgentHandlers (the
    env's spaces are read from the first)."""
    name: str

    def document(self, seed: int | None, rng: np.random.Generator | None = None) -> MissionDocument:
        """The mission for ``reset(seed=seed)``; ``rng`` is the env's generator (None: the first
        document, which the env's spaces are read from)."""
        ...


def pin_seeds(xml: str, seed: int) -> MissionDocument:
    """``xml`` with every seed Malmo would draw at random set to ``seed``."""
    mission = mission_element(xml)
    table = spaces_data()["seeds"]
    seeded = []
    for element_name, attribute in table["attributes"].items():
        for element in mission.iter(f"{{{NS}}}{element_name}"):
            if not (element.get(attribute) or "").strip():
                element.set(attribute, str(seed))
                seeded.append(f"{element_name}@{attribute}")
    for path in table["random_text"]:
        parent_name, child_name = path.split("/")
        for parent in mission.iter(f"{{{NS}}}{parent_name}"):
            for element in parent.findall(f"{{{NS}}}{child_name}"):
                if (element.text or "").strip() == "random":
                    element.text = str(seed)
                    seeded.append(path)
    if not seeded:
        return MissionDocument(xml)
    return MissionDocument(etree.tostring(mission, encoding="unicode"), tuple(seeded))


@dataclass(frozen=True)
class MissionText:
    """One fixed mission document."""
    xml: str
    name: str = "mission"

    def document(self, seed: int | None, rng: np.random.Generator | None = None) -> MissionDocument:
        return MissionDocument(self.xml) if seed is None else pin_seeds(self.xml, seed)


def mission_source(mission: "MissionSource | str | os.PathLike[str]") -> MissionSource:
    """A source from a mission file's path, a mission XML string, or a source as it is."""
    if isinstance(mission, MissionSource):
        return mission
    if isinstance(mission, str) and "<Mission" in mission:
        return MissionText(mission)
    path = Path(mission)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise FileNotFoundError(f"{path}: cannot read the mission file ({exc.strerror or exc})") from None
    if "<Mission" not in text:
        raise ValueError(f"{path}: not a Malmo mission (no <Mission> element)")
    return MissionText(text, path.stem)
