"""The static game: items and recipes, the town map, the navigation maze and A* over it.

``load_world(dir)`` reads the authors' published files (verified against their SHA-256) into
immutable objects. The package is neutral ground: the mission generator (``mission_xml``) and the
harness both import it, and it imports neither; so do the terms they share
(:mod:`clt_world.mission_terms`) and the project's data files (:mod:`clt_world.paths`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path

from clt_world.astar import PathFinder, Unreachable
from clt_world.files import DataError
from clt_world.items import Item, ItemTable, load_items
from clt_world.maze import Maze, load_maze
from clt_world.town import MAP_SETS, Location, Rect, Town, load_town

__all__ = ["World", "load_world", "DataError", "Unreachable", "Item", "ItemTable", "Location", "Maze",
           "PathFinder", "Rect", "Town", "MAP_SETS"]


@dataclass(frozen=True, eq=False)
class World:
    items: ItemTable
    town: Town
    maze: Maze
    source: Path

    @cached_property
    def paths(self) -> PathFinder:
        return PathFinder(self.maze)


@lru_cache(maxsize=4)
def _load(directory: Path, verify: bool) -> World:
    town = load_town(directory, verify)
    return World(items=load_items(directory, verify), town=town,
                 maze=load_maze(directory, town.extent, verify), source=directory)


def load_world(clt_dir: str | Path, verify: bool = True) -> World:
    """Load (once per process and directory) the authors' items, town map and maze."""
    return _load(Path(clt_dir).resolve(), verify)
