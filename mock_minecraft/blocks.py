"""Block types of Minecraft 1.11.2: names, numeric ids and collision boxes.

Collision comes from the PyPI package ``minecraft-data`` (``blocks.json`` and
``blockCollisionShapes.json`` of 1.11), as the game itself defines it. Its shapes are static per
metadata value; ``data/block_overrides.json`` adds what those miss: arms that fences, panes and
walls grow towards their neighbours, slipperiness, and the metadata a ``face`` attribute selects.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass
from functools import cached_property
from importlib import resources

import minecraft_data

MINECRAFT_VERSION = "1.11.2"
OVERRIDES_FILE = resources.files("mock_minecraft") / "data" / "block_overrides.json"

Box = tuple[float, float, float, float, float, float]
FULL_CUBE: Box = (0.0, 0.0, 0.0, 1.0, 1.0, 1.0)
#: Neighbour offsets (dx, dz) of the four sides a connecting block can grow an arm towards.
SIDES = {"north": (0, -1), "south": (0, 1), "west": (-1, 0), "east": (1, 0)}


@dataclass(frozen=True)
class ConnectRule:
    """How a fence, pane or wall joins its neighbours (vanilla's connection rules)."""
    post: Box
    arms: dict[str, Box]
    partners: frozenset[str]
    to_full_cubes: bool
    to_opaque_full_cubes: bool
    never: frozenset[str]


@dataclass(frozen=True, slots=True)
class BlockState:
    """One block type with one metadata value, as the world stores it."""
    index: int
    name: str
    meta: int
    boxes: tuple[Box, ...]
    slipperiness: float
    opaque: bool
    connect: ConnectRule | None
    #: Vanilla's ``World.isBlockFullCube``: an item pushed out of a block does not go this way.
    blocks_push: bool = False

    @property
    def full_cube(self) -> bool:
        return self.boxes == (FULL_CUBE,)


class UnknownBlock(ValueError):
    """A block name or id that Minecraft 1.11.2 does not have."""


class BlockRegistry:
    """Every block state the mock has met, by index; index 0 is air."""

    def __init__(self) -> None:
        data = minecraft_data(MINECRAFT_VERSION)
        self._blocks = data.blocks_name
        self._by_id = {b["id"]: b["name"] for b in data.blocks_list}
        self._shapes = data.blockCollisionShapes
        self._overrides = json.loads(OVERRIDES_FILE.read_text())
        self.states: list[BlockState] = []
        self._index: dict[tuple[str, int], int] = {}
        self._lock = threading.Lock()       # sessions register states from several threads
        self.air = self.state("air")

    @cached_property
    def _connect_rules(self) -> dict[str, ConnectRule]:
        groups = {name: set(members) for name, members in self._overrides["groups"].items()}
        special = self._overrides["same_family_connects"]
        rules: dict[str, ConnectRule] = {}
        for spec in self._overrides["connecting"].values():
            for member in spec["members"]:
                group_names = special.get(member, spec["connects_to_groups"])
                partners = set().union(*(groups[g] for g in group_names))
                rules[member] = ConnectRule(
                    post=tuple(spec["post"]), arms={k: tuple(v) for k, v in spec["arms"].items()},
                    partners=frozenset(partners), to_full_cubes=spec.get("connects_to_full_cubes", False),
                    to_opaque_full_cubes=spec.get("connects_to_opaque_full_cubes", False),
                    never=frozenset(spec["never_connects_to"]))
        return rules

    def name_of_id(self, block_id: int) -> str:
        try:
            return self._by_id[block_id]
        except KeyError:
            raise UnknownBlock(f"no block with id {block_id} in Minecraft {MINECRAFT_VERSION}") from None

    def is_block(self, name: str) -> bool:
        return name in self._blocks

    def meta_for_face(self, name: str, face: str | None) -> int:
        """The metadata that Malmo's ``face`` attribute gives a facing-dependent block."""
        if not face:
            return 0
        facing = self._overrides["facing_metadata"]
        for suffix, family in facing["name_suffixes"].items():
            if name.endswith(suffix):
                return facing["families"][family].get(face.upper(), 0)
        return 0

    def state(self, name: str, meta: int = 0) -> int:
        """The index of block ``name`` with metadata ``meta``, registering it on first use."""
        key = (name, meta)
        index = self._index.get(key)
        if index is not None:
            return index
        with self._lock:
            index = self._index.get(key)
            return index if index is not None else self._register(name, meta)

    def _register(self, name: str, meta: int) -> int:
        key = (name, meta)
        block = self._blocks.get(name)
        if block is None:
            raise UnknownBlock(f"no block named {name!r} in Minecraft {MINECRAFT_VERSION}")
        boxes = self._boxes(name, meta, block)
        slip = self._overrides["slipperiness"]
        state = BlockState(
            index=len(self.states), name=name, meta=meta, boxes=boxes,
            slipperiness=slip.get(name, slip["_default"]),
            opaque=not block.get("transparent", False), connect=self._connect_rules.get(name),
            blocks_push=_average_edge(boxes) >= 1.0)
        self.states.append(state)
        self._index[key] = state.index
        return state.index

    def _boxes(self, name: str, meta: int, block: dict) -> tuple[Box, ...]:
        rule = self._connect_rules.get(name)
        if rule is not None:
            return (rule.post,)
        shape_ids = self._shapes["blocks"].get(name)
        if shape_ids is None:
            return (FULL_CUBE,) if block.get("boundingBox") == "block" else ()
        if isinstance(shape_ids, list):
            shape_ids = shape_ids[meta] if meta < len(shape_ids) else shape_ids[0]
        return tuple(tuple(float(v) for v in box) for box in self._shapes["shapes"][str(shape_ids)])

    def connects(self, rule: ConnectRule, neighbour: BlockState) -> bool:
        """Whether a block with ``rule`` grows an arm towards ``neighbour``."""
        if neighbour.name in rule.never:
            return False
        if neighbour.name in rule.partners:
            return True
        if rule.to_full_cubes and neighbour.full_cube:
            return True
        return rule.to_opaque_full_cubes and neighbour.full_cube and neighbour.opaque


def _average_edge(boxes: tuple[Box, ...]) -> float:
    """The average edge of the boxes' bounding box (0 for no box): vanilla's full-cube test is
    this >= 1 on a block's collision bounding box, so stairs count and slabs, chests and fence
    posts do not (a fence's or pane's arms towards its neighbours are left out here)."""
    if not boxes:
        return 0.0
    return sum(max(b[i + 3] for b in boxes) - min(b[i] for b in boxes) for i in range(3)) / 3.0
