"""What the walker would see standing at a point near the body: its ``item_obs`` and ``block_obs``,
cut from the wider ``item_look`` and ``block_look`` ranges of a teleporting agent's mission.
All four extents are the mission's own (:class:`~harness.malmo.mission_ranges.MissionRanges`).

A teleporting agent walks each stretch in its walker's model before it jumps the body there
(:mod:`harness.agent.navigation`); at every tick of the stretch it is shown this view of the model's
position, so it sees what the walker would have seen at that tick: the items within Malmo's
strict ``|d| < range`` of the model's feet, and the blocks of the grid around its floored
position, x fastest, then z, then y, as Malmo lists them. Pure: observations in, observations out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from clt_world.mission_terms import BLOCK_LOOK, BLOCK_OBS, ITEM_LOOK, ITEM_OBS
from harness.malmo.mission_ranges import MissingRange, MissionRanges
from harness.malmo.observation import Observation

#: Vanilla's pickup: an item whose box (0.25 wide and tall) meets the player's box (0.6 x 1.8 x
#: 0.6) grown by 1.0 sideways and 0.5 up and down (``../shared/minecraft/PHYSICS.md``).
PICKUP_REACH, PICKUP_REACH_Y = 1.0, 0.5
ITEM_HALF_WIDTH, ITEM_HEIGHT, BODY_HEIGHT, BODY_HALF_WIDTH = 0.125, 0.25, 1.8, 0.3


class MissingLookAround(MissingRange):
    """The mission a teleporting agent runs has no look-around ranges, or ones it cannot cut from."""


_TELEPORT = "teleport motion (missions built for it carry the look-around)"


class LookExtents(NamedTuple):
    """A teleporting mission's look-around and the walker's view, as its ranges give them."""
    half: int                          # the look-around grid's half-width (a square around the body)
    gmin: tuple[int, int, int]         # the walker's block_obs corners
    gmax: tuple[int, int, int]
    item_range: tuple[float, ...]      # the walker's item_obs half-widths
    #: how far (in x and in z) from the body a view can be cut: its grid window lies in the
    #: look-around's while the floored positions differ by at most ``half`` less the view's widest
    #: side (``max(-gmin, gmax)`` in x and z); its items, strictly within range of the walker, are
    #: strictly within the look's; and the items the walker's box could pick up are among the look's
    reach: float


def look_extents(ranges: MissionRanges) -> LookExtents:
    """The look-around's and the walker's extents from the mission's ranges; the look-around must
    be a square around the body, as deep as ``block_obs``."""
    try:
        look = ranges.entity_range(ITEM_LOOK, _TELEPORT)
        (lx0, ly0, lz0), (lx1, ly1, lz1) = ranges.grid(BLOCK_LOOK, _TELEPORT)
        gmin, gmax = ranges.grid(BLOCK_OBS, "the walker's view")
        item = ranges.entity_range(ITEM_OBS, "the walker's view")
    except MissingRange as exc:
        raise MissingLookAround(str(exc)) from None
    if not (-lx0 == lx1 == -lz0 == lz1 >= 0) or (ly0, ly1) != (gmin[1], gmax[1]):
        raise MissingLookAround(f"the mission's Grid {BLOCK_LOOK!r} ({lx0}, {ly0}, {lz0})..({lx1}, {ly1}, {lz1}) "
                                f"should be a square around the agent, y {gmin[1]}..{gmax[1]} as {BLOCK_OBS!r}'s")
    reach = min(lx1 - max(-gmin[0], gmax[0], -gmin[2], gmax[2]),
                look[0] - item[0], look[2] - item[2],
                min(look[0], look[2]) - (BODY_HALF_WIDTH + PICKUP_REACH + ITEM_HALF_WIDTH))
    return LookExtents(lx1, gmin, gmax, item, reach)


class LookAround:
    """One observation's wider ranges, and the views of the walker they hold."""

    def __init__(self, obs: Observation, ranges: MissionRanges):
        extents = look_extents(ranges)
        half, self.gmin, self.gmax, self.item_range = extents.half, extents.gmin, extents.gmax, extents.item_range
        self.reach = extents.reach
        grid = obs.grids.get(BLOCK_LOOK)
        size = 2 * half + 1
        layers = self.gmax[1] - self.gmin[1] + 1
        if grid is None or obs.x is None or obs.z is None or obs.y is None or len(grid) != size * size * layers:
            raise MissingLookAround(f"teleport motion needs the observation's {BLOCK_LOOK!r} grid of {size} x "
                                    f"{layers} x {size} blocks and the agent's position (missions built for "
                                    "teleport motion carry them)")
        self.grid, self.size, self.half = grid, size, half
        self.x, self.z = obs.x, obs.z
        self.fx, self.fy, self.fz = math.floor(obs.x), math.floor(obs.y), math.floor(obs.z)
        self.items = obs.entities.get(ITEM_LOOK, ())
        self._others = obs.items_in(ITEM_LOOK)          # not the agent itself
        #: nothing in the look-around moves: what it shows stays true while the walker walks on
        self.settled = not any(e.moving for e in self.items)
        #: per height of the walker's feet: (index, x, z) of the items at its height, where
        #: item_obs can show them, and (x, z) of those its pickup box reaches
        self._level: dict[float, tuple[tuple[int, float, float], ...]] = {}
        self._reachable: dict[float, tuple[tuple[float, float], ...]] = {}
        self._since: tuple[float, float, float, float, tuple[int, ...]] | None = None   # (x, y, z, margin, in range)
        self._clear_since: tuple[float, float, float, float] | None = None         # (x, y, z, margin)
        self._cut_at: tuple[int, int] | None = None        # the last view's grid window, and where
        self._cut: tuple[str, ...] = ()

    def covers(self, x: float, z: float, slack: float = 0.0) -> bool:
        """Whether the walker's view at (x, z), and at any point within ``slack`` of it, is in here."""
        return abs(x - self.x) + slack <= self.reach and abs(z - self.z) + slack <= self.reach

    def in_range(self, x: float, y: float, z: float) -> tuple[int, ...]:
        """Which of the look-around's items the walker's ``item_obs`` holds at (x, y, z). Worked
        out anew only once the walker has moved as far as the nearest item's range edge was (or
        up or down): short of it, none can have come or gone."""
        since = self._since
        if since is not None and y == since[1] and abs(x - since[0]) < since[3] and abs(z - since[2]) < since[3]:
            return since[4]
        rx, ry, rz = self.item_range
        level = self._level.get(y)
        if level is None:
            level = self._level[y] = tuple((k, e.x, e.z) for k, e in enumerate(self.items) if abs(e.y - y) < ry)
        inside, margin = [], math.inf
        for k, ex, ez in level:
            dx, dz = abs(ex - x), abs(ez - z)
            if dx < rx and dz < rz:
                inside.append(k)
            margin = min(margin, abs(dx - rx), abs(dz - rz))
        found = tuple(inside)
        self._since = (x, y, z, margin, found)
        return found

    def within_pickup(self, box: Sequence[float]) -> bool:
        """Whether a walker whose box is ``box`` (minX, minY, minZ, maxX, maxY, maxZ) would pick up
        one of the look-around's items now (once its pickup delay is over): its box grown by the
        pickup reach meets the item's, strictly, as the game tests it. Worked out anew only once
        the box has moved as far as the nearest item was from that reach (or up or down)."""
        x0, y, z0, x1, _, z1 = box
        since = self._clear_since
        x, z = (x0 + x1) / 2.0, (z0 + z1) / 2.0
        if since is not None and y == since[1] and abs(x - since[0]) < since[3] and abs(z - since[2]) < since[3]:
            return False
        reachable = self._reachable.get(y)
        if reachable is None:
            y0, y1 = y - PICKUP_REACH_Y, y + BODY_HEIGHT + PICKUP_REACH_Y
            reachable = self._reachable[y] = tuple((e.x, e.z) for e in self._others
                                                   if e.y + ITEM_HEIGHT > y0 and e.y < y1)
        gx0, gx1, gz0, gz1 = x0 - PICKUP_REACH, x1 + PICKUP_REACH, z0 - PICKUP_REACH, z1 + PICKUP_REACH
        margin = math.inf
        for ex, ez in reachable:
            ix0, ix1, iz0, iz1 = ex - ITEM_HALF_WIDTH, ex + ITEM_HALF_WIDTH, ez - ITEM_HALF_WIDTH, ez + ITEM_HALF_WIDTH
            if ix1 > gx0 and ix0 < gx1 and iz1 > gz0 and iz0 < gz1:
                self._clear_since = None
                return True
            margin = min(margin, max(gx0 - ix1, ix0 - gx1, gz0 - iz1, iz0 - gz1))
        self._clear_since = (x, y, z, margin)
        return False

    def view(self, x: float, y: float, z: float, yaw: float, total_time: int) -> Observation:
        """The walker's observation standing at (x, y, z), facing ``yaw``, at ``total_time``."""
        items = tuple(self.items[k] for k in self.in_range(x, y, z))
        gmin = self.gmin
        gx, gz = math.floor(x) + gmin[0] - (self.fx - self.half), math.floor(z) + gmin[2] - (self.fz - self.half)
        if math.floor(y) != self.fy:
            raise ValueError(f"a view at y = {y} from a look-around at y = {self.fy}: a step out of its layers needs a look from there")
        if (gx, gz) != self._cut_at:      # a walker stays in a column for several views
            self._cut_at, self._cut = (gx, gz), self._grid_window(gx, gz)
        return Observation(x=x, y=y, z=z, yaw=yaw, total_time=total_time,
                           entities={ITEM_OBS: items}, grids={BLOCK_OBS: self._cut})

    def _grid_window(self, gx: int, gz: int) -> tuple[str, ...]:
        """The walker's ``block_obs`` grid, whose corner is at (gx, gz) of the look-around's."""
        gmin, gmax = self.gmin, self.gmax
        width = gmax[0] - gmin[0] + 1
        rows = gmax[2] - gmin[2] + 1
        grid: list[str] = []
        size = self.size
        for layer in range(gmax[1] - gmin[1] + 1):
            base = layer * size * size
            for row in range(gz, gz + rows):
                start = base + row * size + gx
                grid.extend(self.grid[start:start + width])
        return tuple(grid)
