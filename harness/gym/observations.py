"""The observation space of a mission, and each observation JSON (with its frame) as that space's
arrays.

A ``Dict`` with one entry per producer the mission has:

- ``pov``: the VideoProducer's frame, ``uint8`` height x width x 3 (x 4 with ``want_depth``),
  rows top-down (Malmo sends them bottom-up);
- ``stats``: ObservationFromFullStats as a ``float32`` vector, in ``clt_world/data/gym_spaces.yaml``'s order
  and within its ranges;
- one entry per ObservationFromGrid ``Grid``, under its name: block ids (``int16``), shaped
  (y, z, x) as Malmo lists the cells;
- one entry per ObservationFromNearbyEntities ``Range``, under its name: ``max_entities`` rows of
  ``ENTITY_FIELDS`` (``float32``), the agent itself left out, nearest first, positions relative to
  the agent, unused rows all zero;
- ``inventory``: ObservationFromFullInventory's 41 player slots as (item id, count) (``int32``).

Malmo's keys are not all in every JSON (FullStats lags and is missing at first, a Range of
``update_frequency`` N fires every N ticks): a key that is missing keeps its last value (at first:
zeros, and -1 for grid cells not yet seen). Everything a mission sends, producers the space does
not map included, stays readable on the env's ``last_observation``.
"""

from __future__ import annotations

import logging

import numpy as np
from gymnasium import spaces

from harness.gym.handlers import MissionHandlers, Range, spaces_data
from harness.gym.vocabulary import UNKNOWN, block_codes, entity_code, item_codes, max_block_code, max_code
from harness.malmo.observation import Observation

log = logging.getLogger(__name__)

ENTITY_FIELDS = ("present", "kind", "dx", "dy", "dz", "quantity")
RESERVED = ("pov", "stats", "inventory")


class ObservationMapping:
    """Observation JSON + frame -> a dict of arrays, for one mission's handlers."""

    def __init__(self, handlers: MissionHandlers, max_entities: int = 16):
        if max_entities < 1:
            raise ValueError(f"max_entities: {max_entities} should be at least 1")
        self.handlers = handlers
        self.max_entities = max_entities
        stats = spaces_data()["full_stats"] if handlers.full_stats else []
        self.stats_keys: tuple[str, ...] = tuple(key for key, _low, _high in stats)
        self.stats_low = np.array([low for _key, low, _high in stats], np.float32)
        self.stats_high = np.array([high for _key, _low, high in stats], np.float32)
        self.slots = int(spaces_data()["inventory_slots"])
        self.max_stack = int(spaces_data()["max_stack"])
        self._slot_keys = [(f"InventorySlot_{i}_item", f"InventorySlot_{i}_size") for i in range(self.slots)]
        self._check_names()
        self.space = spaces.Dict(self._spaces())
        self._blocks = block_codes()
        self._items = item_codes()
        self._current: dict[str, np.ndarray] = {}
        self._last_slots: list | None = None
        self._bad_frame = False

    def _check_names(self) -> None:
        seen: set[str] = set(RESERVED)
        for kind, name in [("Grid", g.name) for g in self.handlers.grids] + [("Range", r.name) for r in self.handlers.ranges]:
            if not name or name in seen:
                raise ValueError(f"the mission's {kind} {name!r}: its name is empty or taken (by {', '.join(RESERVED)}, "
                                 "or another Grid or Range); the observation space keys them by name")
            seen.add(name)

    def _spaces(self) -> dict[str, spaces.Space]:
        height, width, channels = self.handlers.video
        out: dict[str, spaces.Space] = {"pov": spaces.Box(0, 255, (height, width, channels), np.uint8)}
        if self.stats_keys:
            out["stats"] = spaces.Box(self.stats_low, self.stats_high, (len(self.stats_keys),), np.float32)
        for grid in self.handlers.grids:
            out[grid.name] = spaces.Box(UNKNOWN, max_block_code(), grid.shape, np.int16)
        for r in self.handlers.ranges:
            out[r.name] = self._range_space(r)
        if self.handlers.inventory:
            low = np.tile(np.array([UNKNOWN, 0], np.int32), (self.slots, 1))
            high = np.tile(np.array([max_code(), self.max_stack], np.int32), (self.slots, 1))
            out["inventory"] = spaces.Box(low, high, (self.slots, 2), np.int32)
        return out

    def _range_space(self, r: Range) -> spaces.Box:
        """present 0/1, kind -1..max code, offsets within the range's half-widths, quantity 0..max stack."""
        xr, yr, zr = r.extent
        low = np.array([0, UNKNOWN, -xr, -yr, -zr, 0], np.float32)
        high = np.array([1, max_code(), xr, yr, zr, self.max_stack], np.float32)
        shape = (self.max_entities, len(ENTITY_FIELDS))
        return spaces.Box(np.broadcast_to(low, shape), np.broadcast_to(high, shape), shape, np.float32)

    def reset(self) -> None:
        """A new mission: nothing seen yet."""
        self._current = {key: self._empty(key, space) for key, space in self.space.spaces.items()}
        self._last_slots: list | None = None

    @staticmethod
    def _empty(key: str, space: spaces.Space) -> np.ndarray:
        assert isinstance(space, spaces.Box)
        fill = UNKNOWN if space.dtype == np.int16 else 0
        return np.full(space.shape, fill, space.dtype)

    def convert(self, observation: Observation, frame: bytes, fresh: bool) -> dict[str, np.ndarray]:
        """The arrays for this step: new arrays where something arrived, copies of the last step's
        where nothing did (Gymnasium wants every step's observation to be the caller's own)."""
        current = dict(self._current)
        if frame:
            current["pov"] = self._frame(frame, current["pov"])
        if fresh:
            raw = observation.raw
            if self.stats_keys and any(k in raw for k in self.stats_keys):
                current["stats"] = self._stats(raw, current["stats"])
            for grid in self.handlers.grids:
                cells = observation.grids.get(grid.name)
                if cells is not None:
                    current[grid.name] = self._grid(cells, current[grid.name])
            for r in self.handlers.ranges:
                if r.name in observation.entities:
                    current[r.name] = self._entities(observation, r)
            if "inventory" in current and self._has_inventory(raw):
                current["inventory"] = self._inventory(observation)
        self._current = current
        return {key: value.copy() for key, value in current.items()}

    # -- producers -----------------------------------------------------------------------------
    def _frame(self, frame: bytes, last: np.ndarray) -> np.ndarray:
        if len(frame) != last.size:
            if not self._bad_frame:
                log.warning("a frame of %d bytes where the VideoProducer's %s needs %d: frames of this size are "
                            "not used", len(frame), "x".join(map(str, last.shape)), last.size)
                self._bad_frame = True
            return last
        return np.frombuffer(frame, np.uint8).reshape(last.shape)[::-1].copy()

    def _stats(self, raw: dict, last: np.ndarray) -> np.ndarray:
        values = [raw.get(key) for key in self.stats_keys]
        out = np.array([v if isinstance(v, (bool, int, float)) else np.nan for v in values], np.float64)
        out = np.where(np.isfinite(out), out, last).astype(np.float32)
        return np.clip(out, self.stats_low, self.stats_high, out=out)

    def _grid(self, cells: tuple[str, ...], last: np.ndarray) -> np.ndarray:
        if len(cells) != last.size:
            return last
        codes = self._blocks
        return np.fromiter((codes.get(c, UNKNOWN) for c in cells), np.int16, len(cells)).reshape(last.shape)

    def _agent_position(self, observation: Observation, name: str) -> tuple[float, float, float]:
        for e in observation.entities.get(name, ()):
            if e.name == self.handlers.agent_name:
                return e.x, e.y, e.z
        if observation.x is not None and observation.y is not None and observation.z is not None:
            return observation.x, observation.y, observation.z
        return 0.0, 0.0, 0.0

    def _entities(self, observation: Observation, r: Range) -> np.ndarray:
        ax, ay, az = self._agent_position(observation, r.name)
        rows = sorted(((e.x - ax, e.y - ay, e.z - az, e) for e in observation.entities[r.name]
                       if e.name != self.handlers.agent_name),
                      key=lambda r: (r[0] * r[0] + r[1] * r[1] + r[2] * r[2], r[3].name))
        out = np.zeros((self.max_entities, len(ENTITY_FIELDS)), np.float32)
        for i, (dx, dy, dz, e) in enumerate(rows[:self.max_entities]):
            out[i] = (1.0, entity_code(e.name), dx, dy, dz, e.quantity)
        return np.clip(out, self.space[r.name].low, self.space[r.name].high, out=out)

    @staticmethod
    def _has_inventory(raw: dict) -> bool:
        return "inventory" in raw or "InventorySlot_0_item" in raw

    def _inventory(self, observation: Observation) -> np.ndarray:
        raw, items = observation.raw, self._items
        listed = raw.get("inventory")
        if isinstance(listed, list):        # flat="false": the non-empty slots of every inventory
            slots = [(s.get("index"), s.get("type"), s.get("quantity")) for s in listed
                     if isinstance(s, dict) and s.get("inventory", "inventory") == "inventory"]
        else:                               # flat: InventorySlot_<i>_item and _size for every slot
            slots = [(i, raw.get(item_key), raw.get(size_key)) for i, (item_key, size_key) in enumerate(self._slot_keys)]
        if slots == self._last_slots:       # the inventory seldom changes: its array is kept
            return self._current["inventory"]
        self._last_slots = slots
        rows = [[0, 0] for _ in range(self.slots)]       # air, nothing
        for index, item, size in slots:
            if isinstance(index, int) and 0 <= index < self.slots and item is not None:
                count = int(size) if isinstance(size, (int, float)) else 0
                rows[index] = [items.get(str(item), UNKNOWN), min(max(count, 0), self.max_stack)]
        return np.array(rows, np.int32)
