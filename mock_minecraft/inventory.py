"""The player's 41-slot inventory (0-8 hotbar, 9-35 main, 36-39 armour, 40 off-hand).

Stack sizes come from minecraft-data's 1.11 item and block lists. Adding follows
``InventoryPlayer.addItemStackToInventory``: top up a matching stack first, then the first empty
slot of 0..35. The observation fragment is cached and rebuilt only after a change.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import minecraft_data

from mock_minecraft.blocks import MINECRAFT_VERSION
from mock_minecraft.jsonfmt import json_string

SLOTS = 41
MAIN_SLOTS = 36
HOTBAR = 9
SUBTYPES_FILE = resources.files("mock_minecraft") / "data" / "item_subtypes.json"


@lru_cache(maxsize=None)
def _stack_sizes() -> dict[str, int]:
    data = minecraft_data(MINECRAFT_VERSION)
    sizes = {b["name"]: b.get("stackSize", 64) or 64 for b in data.blocks_list}
    sizes.update({i["name"]: i.get("stackSize", 64) or 64 for i in data.items_list})
    return sizes


def max_stack(name: str) -> int:
    return _stack_sizes().get(name, 64)


@lru_cache(maxsize=None)
def _subtypes() -> dict[str, tuple[str, list[tuple[str, str | None, str | None]]]]:
    items = json.loads(SUBTYPES_FILE.read_text())["items"]
    return {name: (entry["select"], [tuple(t) for t in entry["subtypes"]]) for name, entry in items.items()}


@dataclass(slots=True)
class Stack:
    """Some items of one kind: name and metadata (``meta``); ``colour`` and ``variant`` are what
    Malmo reports for that metadata (None: nothing)."""
    name: str
    count: int
    colour: str | None = None
    variant: str | None = None
    meta: int = 0

    def same_kind(self, other: "Stack") -> bool:
        return self.name == other.name and self.meta == other.meta


def item_stack(name: str, count: int = 1, colour: str | None = None, variant: str | None = None) -> Stack:
    """The stack Malmo makes for a DrawItem or an AgentStart inventory object: the ``colour`` or
    ``variant`` attribute picks the item's subtype (its metadata), and the metadata alone decides
    the colour/variation Malmo reports (``data/item_subtypes.json``): a bare wool is WHITE, planks
    are oak, and a diamond reports no colour whatever the XML says."""
    entry = _subtypes().get(name)
    if entry is None:
        return Stack(name, count)
    select, subtypes = entry
    wanted = (colour if select == "colour" else variant) or ""
    meta = next((i for i, (key, _, _) in enumerate(subtypes) if key.lower() == wanted.lower()), 0)
    _, reported_colour, reported_variant = subtypes[meta]
    return Stack(name, count, reported_colour, reported_variant, meta)


class Inventory:
    def __init__(self) -> None:
        self.slots: list[Stack | None] = [None] * SLOTS
        self.current = 0
        self._json: str | None = None
        self._json_flat = True

    def changed(self) -> None:
        self._json = None

    def add(self, stack: Stack) -> int:
        """Put as much of ``stack`` as fits; returns how many were taken."""
        limit = max_stack(stack.name)
        left = stack.count
        order = [self.current, 40] + [i for i in range(MAIN_SLOTS) if i != self.current]
        for i in order:
            held = self.slots[i]
            if left and held is not None and held.same_kind(stack) and held.count < limit:
                take = min(limit - held.count, left)
                held.count += take
                left -= take
        for i in range(MAIN_SLOTS):
            if left and self.slots[i] is None:
                take = min(limit, left)
                self.slots[i] = Stack(stack.name, take, stack.colour, stack.variant, stack.meta)
                left -= take
        if left != stack.count:
            self.changed()
        return stack.count - left

    def put(self, slot: int, stack: Stack) -> None:
        """Fill a slot directly (AgentStart/Inventory)."""
        if 0 <= slot < SLOTS:
            self.slots[slot] = stack
            self.changed()

    def swap(self, a: int, b: int) -> None:
        if 0 <= a < SLOTS and 0 <= b < SLOTS:
            self.slots[a], self.slots[b] = self.slots[b], self.slots[a]
            self.changed()

    def combine(self, into: int, source: int) -> None:
        if not (0 <= into < SLOTS and 0 <= source < SLOTS) or into == source:
            return
        target, other = self.slots[into], self.slots[source]
        if target is None or other is None or not target.same_kind(other):
            return
        take = min(max_stack(target.name) - target.count, other.count)
        target.count += take
        other.count -= take
        if other.count == 0:
            self.slots[source] = None
        self.changed()

    def take_current(self) -> Stack | None:
        """Remove and return the held hotbar stack (discardCurrentItem)."""
        stack = self.slots[self.current]
        self.slots[self.current] = None
        self.changed()
        return stack

    def select(self, hotbar_slot: int) -> None:
        if 0 <= hotbar_slot < HOTBAR:
            self.current = hotbar_slot
            self.changed()

    def count(self, name: str) -> int:
        return sum(s.count for s in self.slots if s is not None and s.name == name)

    def json_fragment(self, flat: bool) -> str:
        """The keys ObservationFromFullInventory writes, without braces."""
        if self._json is None or self._json_flat != flat:
            self._json_flat = flat
            self._json = self._build(flat)
        return self._json

    def _build(self, flat: bool) -> str:
        parts: list[str] = []
        if flat:
            for i, s in enumerate(self.slots):
                if s is None:
                    parts.append(f'"InventorySlot_{i}_size":0,"InventorySlot_{i}_item":"air"')
                    continue
                parts.append(f'"InventorySlot_{i}_size":{s.count}')
                if s.colour:
                    parts.append(f'"InventorySlot_{i}_colour":{json_string(s.colour)}')
                if s.variant:
                    parts.append(f'"InventorySlot_{i}_variant":{json_string(s.variant)}')
                parts.append(f'"InventorySlot_{i}_item":{json_string(s.name)}')
        else:
            objects = []
            for i, s in enumerate(self.slots):
                if s is None:
                    continue
                fields = []
                if s.colour:
                    fields.append(f'"colour":{json_string(s.colour)}')
                if s.variant:
                    fields.append(f'"variant":{json_string(s.variant)}')
                fields += [f'"type":{json_string(s.name)}', f'"index":{i}', f'"quantity":{s.count}',
                           '"inventory":"inventory"']
                objects.append("{" + ",".join(fields) + "}")
            parts.append('"inventory":[' + ",".join(objects) + "]")
        parts.append(f'"inventoriesAvailable":[{{"name":"inventory","size":{SLOTS}}}]')
        parts.append(f'"currentItemIndex":{self.current}')
        return ",".join(parts)
