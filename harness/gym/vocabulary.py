"""Block, item and entity names as numbers, so grids, inventories and entity lists fit fixed-shape
integer arrays: Minecraft 1.11.2's own numeric ids (minecraft-data), as ``clt_world/data/gym_spaces.yaml``
describes.
"""

from __future__ import annotations

from functools import lru_cache

import minecraft_data

from harness.gym.handlers import spaces_data

MINECRAFT_VERSION = "1.11.2"
UNKNOWN = -1


@lru_cache(maxsize=1)
def _tables() -> tuple[dict[str, int], dict[str, int], dict[str, int]]:
    data = minecraft_data(MINECRAFT_VERSION)
    blocks = {b["name"]: int(b["id"]) for b in data.blocks_list}
    items = dict(blocks)
    items.update({i["name"]: int(i["id"]) for i in data.items_list})
    offset = int(spaces_data()["entity_offset"])
    by_folded = {e["name"].replace("_", ""): offset + int(e["id"]) for e in data.entities_list}
    entities = dict(by_folded)
    for legacy, name in spaces_data()["entity_aliases"].items():
        entities[legacy.lower()] = by_folded[name.replace("_", "")]
    return blocks, items, entities


def block_codes() -> dict[str, int]:
    """Block name (registry path, as a Grid reports it) -> block id."""
    return _tables()[0]


def item_codes() -> dict[str, int]:
    """Item name (registry path, as inventories and dropped items report it) -> item id."""
    return _tables()[1]


def entity_code(name: str) -> int:
    """A NearbyEntities name: an item's id, else ``entity_offset`` + the entity's id, else -1."""
    item = item_codes().get(name)
    if item is not None:
        return item
    return _tables()[2].get(name.lower().replace("_", ""), UNKNOWN)


def max_block_code() -> int:
    return max(block_codes().values())


def max_code() -> int:
    """The largest number any name maps to (an entity's)."""
    return max(max(item_codes().values()), max(_tables()[2].values()))
