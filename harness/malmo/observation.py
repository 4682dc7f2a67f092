"""Observation JSON (what Malmo's producers write each tick) as typed, immutable objects.

Keys follow Malmo 0.37 exactly (``XPos``, ``DistanceTravelled``, a NearbyEntities list per range
name, a Grid list per grid name, ``InventorySlot_<i>_item``...). Real Malmo's FullStats keys lag
a tick or more and are absent until the server's first reply, so every field is optional and the
agent checks :attr:`Observation.has_position` before trusting a position.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import orjson

_SLOT = re.compile(r"^InventorySlot_(\d+)_(item|size|colour|variant)$")


class Entity(NamedTuple):
    """One entity of a NearbyEntities range (a tuple: an observation holds dozens, made anew
    every step)."""
    name: str
    x: float
    y: float
    z: float
    quantity: int = 1
    colour: str | None = None
    variation: str | None = None
    id: str = ""
    moving: bool = False        # an item with any of motionX/Y/Z not 0 (falling or pushed)


@dataclass(frozen=True)
class Slot:
    index: int
    item: str
    size: int
    colour: str | None = None
    variant: str | None = None


@dataclass(frozen=True, init=False)
class Observation:
    x: float | None = None
    y: float | None = None
    z: float | None = None
    yaw: float | None = None
    pitch: float | None = None
    name: str | None = None
    distance_travelled: int | None = None   # cm walked (FullStats DistanceTravelled)
    time_alive: int | None = None           # ticks
    total_time: int | None = None           # world ticks (TotalTime)
    entities: dict[str, tuple[Entity, ...]] = field(default_factory=dict)  # per NearbyEntities range
    grids: dict[str, tuple[str, ...]] = field(default_factory=dict)        # per Grid name
    raw: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    def __init__(self, x: float | None = None, y: float | None = None, z: float | None = None,
                 yaw: float | None = None, pitch: float | None = None, name: str | None = None,
                 distance_travelled: int | None = None, time_alive: int | None = None,
                 total_time: int | None = None, entities: dict[str, tuple[Entity, ...]] | None = None,
                 grids: dict[str, tuple[str, ...]] | None = None, raw: dict[str, Any] | None = None):
        """Written out, filling the instance's dict at once: the frozen dataclass's own sets each
        field apart, and a teleporting agent makes an observation nearly every tick."""
        self.__dict__.update(x=x, y=y, z=z, yaw=yaw, pitch=pitch, name=name, distance_travelled=distance_travelled,
                             time_alive=time_alive, total_time=total_time,
                             entities={} if entities is None else entities, grids={} if grids is None else grids,
                             raw={} if raw is None else raw)

    @cached_property
    def inventory(self) -> tuple[Slot, ...]:
        """FullInventory's flat slots (parsed on first use: the agent's loop rarely needs them)."""
        slots: dict[int, dict[str, Any]] = {}
        for key, value in self.raw.items():
            if key.startswith("InventorySlot_"):
                m = _SLOT.match(key)
                if m:
                    slots.setdefault(int(m.group(1)), {})[m.group(2)] = value
        return tuple(Slot(index=i, item=str(v.get("item", "air")), size=int(v.get("size", 0)),
                          colour=v.get("colour"), variant=v.get("variant"))
                     for i, v in sorted(slots.items()))

    @property
    def has_position(self) -> bool:
        return self.x is not None and self.z is not None and self.yaw is not None

    def items_in(self, range_name: str) -> tuple[Entity, ...]:
        """Entities of one NearbyEntities range other than the agent itself (Malmo lists it too)."""
        return tuple(e for e in self.entities.get(range_name, ()) if e.name != self.name)

    def held(self) -> tuple[Slot, ...]:
        """Non-empty inventory slots."""
        return tuple(s for s in self.inventory if s.item != "air" and s.size > 0)


def _num(v: Any) -> float | None:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _int(v: Any) -> int | None:
    return int(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _entities(value: list) -> tuple[Entity, ...]:
    out = []
    for e in value:
        if isinstance(e, dict):
            get = e.get     # (name, x, y, z, quantity, colour, variation, id, moving): positional is faster
            out.append(Entity(str(get("name", "")), float(get("x", 0.0)), float(get("y", 0.0)),
                              float(get("z", 0.0)), int(get("quantity", 1)), get("colour"), get("variation"),
                              str(get("id", "")),
                              "quantity" in e and bool(get("motionX") or get("motionY") or get("motionZ"))))
    return tuple(out)


def _loads(text: str) -> Any:
    """orjson, three times as fast on Malmo's 5 kB observations; the standard library for what
    orjson refuses but Java's lenient JSON writers can send (NaN, Infinity)."""
    try:
        return orjson.loads(text)
    except orjson.JSONDecodeError:
        return json.loads(text)


def parse_observation(text: str, grid_names: tuple[str, ...] = (), range_names: tuple[str, ...] = ()) -> Observation:
    """Parse one observation JSON string. Unknown lists are classified by shape: a list of objects
    is a NearbyEntities range, a list of strings a Grid (names may also be given explicitly)."""
    data = _loads(text) if text else {}
    if not isinstance(data, dict):
        raise ValueError(f"observation JSON is a {type(data).__name__}, not an object")
    entities: dict[str, tuple[Entity, ...]] = {}
    grids: dict[str, tuple[str, ...]] = {}
    for key, value in data.items():
        if type(value) is list and key not in ("inventoriesAvailable", "inventory"):   # json gives plain lists
            if key in grid_names:
                grids[key] = tuple(value)
            elif key in range_names:
                entities[key] = _entities(value)
            elif value and all(isinstance(v, str) for v in value):
                grids[key] = tuple(value)
            elif all(isinstance(v, dict) for v in value):
                entities[key] = _entities(value)
    return Observation(
        x=_num(data.get("XPos")), y=_num(data.get("YPos")), z=_num(data.get("ZPos")),
        yaw=_num(data.get("Yaw")), pitch=_num(data.get("Pitch")),
        name=data.get("Name") if isinstance(data.get("Name"), str) else None,
        distance_travelled=_int(data.get("DistanceTravelled")), time_alive=_int(data.get("TimeAlive")),
        total_time=_int(data.get("TotalTime")),
        entities=entities, grids=grids, raw=data)
