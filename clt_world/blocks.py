"""Block collision shapes of Minecraft 1.11.2, from the game's own data (PyPI ``minecraft-data``,
``blockCollisionShapes.json`` for 1.11): which blocks are full solid cubes, and how high a
block's collision box reaches.

The mission builder sets full cubes into the floor so crowded locations stay walkable; the agent
reads the blocks it sees to find its way around the ones in its path, and to know how its body
walks over them (their slipperiness, ``data/block_slipperiness.yaml``).
"""

from __future__ import annotations

from functools import lru_cache

from clt_world.files import DataError, load_data

_UNIT = [[0, 0, 0, 1, 1, 1]]
SLIPPERINESS_FILE = "block_slipperiness.yaml"


@lru_cache(maxsize=1)
def _shapes() -> tuple[dict, dict]:
    import minecraft_data

    data = minecraft_data("1.11.2").blockCollisionShapes
    return data["blocks"], data["shapes"]


@lru_cache(maxsize=None)
def is_full_cube(malmo_type: str) -> bool:
    blocks, shapes = _shapes()
    ids = blocks.get(malmo_type)
    if ids is None:
        return False
    return all(shapes[str(i)] == _UNIT for i in (ids if isinstance(ids, list) else [ids]))


@lru_cache(maxsize=None)
def collision_boxes(malmo_type: str) -> tuple[tuple[float, ...], ...]:
    """A block's collision boxes in its default state, [minX, minY, minZ, maxX, maxY, maxZ]
    within its cell (none for flowers, torches, rails...; a fence's or pane's post alone)."""
    blocks, shapes = _shapes()
    ids = blocks.get(malmo_type)
    if ids is None:
        return ()
    return tuple(tuple(float(v) for v in b) for b in shapes[str(ids[0] if isinstance(ids, list) else ids)])


@lru_cache(maxsize=None)
def collision_top(malmo_type: str) -> float:
    """Height of a block's collision box in its default state (0 for flowers, torches, rails...).
    A dropped item comes to rest on it, so one on a block lower than 1 is still seen from the
    ground (``item_obs`` spans less than one block up and down)."""
    return max((b[4] for b in collision_boxes(malmo_type)), default=0.0)


@lru_cache(maxsize=1)
def _slipperiness() -> tuple[float, dict[str, float]]:
    data, path = load_data(SLIPPERINESS_FILE, ("default", "blocks"))
    try:
        return float(data["default"]), {str(k): float(v) for k, v in (data["blocks"] or {}).items()}
    except (TypeError, ValueError, AttributeError) as exc:
        raise DataError(f"{path}: default and blocks should be numbers ({exc})") from None


def slipperiness(malmo_type: str | None) -> float:
    """How slippery a block is to walk on (0.6 for most; ice 0.98, slime 0.8)."""
    default, blocks = _slipperiness()
    return blocks.get(malmo_type, default) if malmo_type else default
