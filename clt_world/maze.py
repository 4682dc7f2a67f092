"""The coarse navigation maze: ``maze.xlsx``'s 50 x 50 grid laid over the town's extent.

Rows run north to south (z), columns west to east (x); 1 = blocked. With the extent
x -7..229, z 587..797 a cell is 4.72 x 4.2 blocks, the cell size the authors used.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from clt_world.files import DataError, data_file, read_sheet
from clt_world.town import Rect

Cell = tuple[int, int]  # (row, col) = (z index, x index)


@dataclass(frozen=True, eq=False)
class Maze:
    blocked: np.ndarray  # bool, shape (rows, cols); a private read-only copy
    extent: Rect

    def __post_init__(self) -> None:
        grid = np.array(self.blocked, dtype=bool)
        if grid.ndim != 2:
            raise ValueError("maze grid must be a 2-D boolean array")
        grid.setflags(write=False)
        object.__setattr__(self, "blocked", grid)

    @property
    def shape(self) -> tuple[int, int]:
        return self.blocked.shape  # type: ignore[return-value]

    @property
    def cell_size(self) -> tuple[float, float]:
        """(dx, dz) in blocks."""
        rows, cols = self.shape
        return ((self.extent.xmax - self.extent.xmin) / cols, (self.extent.zmax - self.extent.zmin) / rows)

    def cell_of(self, x: float, z: float) -> Cell:
        """The cell holding world point (x, z); points outside the extent map to the border cell."""
        rows, cols = self.shape
        dx, dz = self.cell_size
        col = int(np.floor((x - self.extent.xmin) / dx))
        row = int(np.floor((z - self.extent.zmin) / dz))
        return (min(max(row, 0), rows - 1), min(max(col, 0), cols - 1))

    def centre(self, cell: Cell) -> tuple[float, float]:
        """World (x, z) of a cell's centre."""
        dx, dz = self.cell_size
        return (self.extent.xmin + (cell[1] + 0.5) * dx, self.extent.zmin + (cell[0] + 0.5) * dz)

    def cell_bounds(self, cell: Cell) -> Rect:
        dx, dz = self.cell_size
        x0, z0 = self.extent.xmin + cell[1] * dx, self.extent.zmin + cell[0] * dz
        return Rect(x0, x0 + dx, z0, z0 + dz)

    def is_free(self, cell: Cell) -> bool:
        return not bool(self.blocked[cell])

    @cached_property
    def free_cells(self) -> np.ndarray:
        """(n, 2) array of the free cells' (row, col), row-major order."""
        return np.argwhere(~self.blocked)

    @cached_property
    def _free_centres(self) -> np.ndarray:
        dx, dz = self.cell_size
        cells = self.free_cells
        return np.column_stack([self.extent.xmin + (cells[:, 1] + 0.5) * dx,
                                self.extent.zmin + (cells[:, 0] + 0.5) * dz])

    def nearest_free(self, x: float, z: float) -> Cell:
        """The free cell nearest to (x, z): its own cell if free, else the free cell whose centre is
        closest (ties: the first in row-major order)."""
        own = self.cell_of(x, z)
        if self.is_free(own) and self.extent.contains(x, z):
            return own
        if len(self.free_cells) == 0:
            raise ValueError("the maze has no free cell")
        d2 = ((self._free_centres - (x, z)) ** 2).sum(axis=1)
        r, c = self.free_cells[int(np.argmin(d2))]
        return (int(r), int(c))

    def snap(self, x: float, z: float) -> tuple[float, float]:
        """(x, z) itself when it lies in a free cell, else the centre of the nearest free cell."""
        cell = self.nearest_free(x, z)
        return (x, z) if cell == self.cell_of(x, z) and self.extent.contains(x, z) else self.centre(cell)


def load_maze(clt_dir: Path, extent: Rect, verify: bool = True) -> Maze:
    """Read maze.xlsx's first sheet (a header row, then one row per z cell)."""
    path = data_file(Path(clt_dir), "maze.xlsx", verify)
    rows = read_sheet(path)[1:]
    grid = [[c for c in row if c is not None] for row in rows]
    grid = [r for r in grid if r]
    if not grid or len({len(r) for r in grid}) != 1:
        raise DataError(f"{path}: the maze rows are not all the same length")
    arr = np.array(grid)
    if not np.isin(arr, (0, 1)).all():
        raise DataError(f"{path}: maze cells must be 0 (free) or 1 (blocked)")
    return Maze(arr.astype(bool), extent)
