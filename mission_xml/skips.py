"""Which items of truth.xlsx a mission does not draw, and why.

Two reasons: Malmo's schema rejects the item's type (``clt_world.malmo_types.rejected_types``:
today only ``end_crystal``), or the type traps, kills or wrecks (``clt_world/data/mission_hazards.yaml``:
water, lava, cobweb, the shulker boxes, ...). Every mission of every map skips the same items.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from clt_world import DataError, ItemTable
from clt_world.files import load_data
from clt_world.malmo_types import rejected_types

HAZARDS_FILE = "mission_hazards.yaml"


@dataclass(frozen=True)
class Hazard:
    malmo_type: str
    reason: str
    authors: bool  # on the authors' problemList (their placement skipped it without a draw)


@dataclass(frozen=True)
class Skipped:
    name: str
    malmo_type: str
    reason: str


@lru_cache(maxsize=1)
def hazards() -> tuple[Hazard, ...]:
    """The hazard list, in file order."""
    data, path = load_data(HAZARDS_FILE, ("hazards",))
    out = []
    for i, entry in enumerate(data["hazards"] or ()):
        where = f"{path}: hazards[{i}]"
        if not isinstance(entry, dict) or not {"type", "reason", "authors"} <= set(entry):
            raise DataError(f"{where}: needs type, reason and authors")
        if not isinstance(entry["authors"], bool):
            raise DataError(f"{where}: authors should be true or false")
        out.append(Hazard(str(entry["type"]), str(entry["reason"]), entry["authors"]))
    types = [h.malmo_type for h in out]
    if len(set(types)) != len(types):
        raise DataError(f"{path}: a type is listed twice")
    return tuple(out)


def hazard_types(authors_only: bool = False) -> frozenset[str]:
    return frozenset(h.malmo_type for h in hazards() if h.authors or not authors_only)


def skipped_items(items: ItemTable) -> tuple[Skipped, ...]:
    """The items no mission draws, in truth.xlsx order."""
    reasons = {r.name: f"Malmo's schema rejects {r.malmo_type}: {r.reason}" for r in rejected_types(items)}
    by_type = {h.malmo_type: h.reason for h in hazards()}
    out = []
    for it in items.items_in_order:
        reason = reasons.get(it.name) or by_type.get(it.malmo_type)
        if reason:
            out.append(Skipped(it.name, it.malmo_type, reason))
    return tuple(out)
