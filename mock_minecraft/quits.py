"""Quit producers: the conditions that end a mission, checked after every tick.

- ServerQuitFromTimeUp / AgentQuitFromTimeUp count game ticks (50 ms each whatever MsPerTick is):
  they fire when ``timeLimitMs - ticks * 50 <= 0``, i.e. after ceil(timeLimitMs / 50) ticks.
- AgentQuitFromReachingPosition: 3-D distance from the feet, as a 32-bit float, <= tolerance.
- AgentQuitFromTouchingBlockType: any block in the cells the player's box (grown by 0.001) reaches.
The mission's ``quit`` command and the client's ``<Quit/>`` end it directly (simulation, session).
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from math import sqrt
from typing import TYPE_CHECKING

from mock_minecraft.jsonfmt import to_float32
from mock_minecraft.mission import Handler, MissionSpec

if TYPE_CHECKING:
    from mock_minecraft.player import Player
    from mock_minecraft.simulation import Mission


def distance_to(player: "Player", x: float, y: float, z: float) -> float:
    """``PositionHelper.calcDistanceFromPlayerToPosition`` (returns a float)."""
    dx, dy, dz = player.x - x, player.y - y, player.z - z
    return to_float32(sqrt(dx * dx + dy * dy + dz * dz))


def block_names(spec: Handler) -> set[str]:
    """The names a BlockSpec's space-separated ``type`` list matches (water also matches
    flowing_water and so on: Malmo compares unlocalised names, which those share)."""
    names = set(spec.attrs.get("type", "").split())
    return names | {f"flowing_{n}" for n in names} | {n[len("flowing_"):] for n in names if n.startswith("flowing_")}


class TimeUp:
    def __init__(self, spec: Handler):
        self.limit_ms = spec.number("timeLimitMs")
        self.description = spec.attrs.get("description", "")

    def check(self, m: "Mission") -> str | None:
        return self.description if self.limit_ms - m.tick * 50 <= 0 else None


class ReachingPosition:
    def __init__(self, spec: Handler):
        self.markers = [(h.number("x"), h.number("y"), h.number("z"), to_float32(h.number("tolerance", 0.5)),
                         h.attrs.get("description", "")) for h in spec.all("Marker")]
        # a town's exits are many markers: a tick looks only at those whose x is near the player's
        self._by_x = sorted(range(len(self.markers)), key=lambda i: self.markers[i][0])
        self._xs = [self.markers[i][0] for i in self._by_x]
        self._reach = max((t for *_, t, _ in self.markers), default=0.0) + 1.0

    def check(self, m: "Mission") -> str | None:
        p = m.player
        px, py, pz = p.x, p.y, p.z
        lo, hi = bisect_left(self._xs, px - self._reach), bisect_right(self._xs, px + self._reach)
        for i in sorted(self._by_x[lo:hi]):      # the first in document order wins
            x, y, z, tolerance, description = self.markers[i]
            dx, dy, dz = px - x, py - y, pz - z
            # a block beyond the tolerance the 32-bit rounding of the distance cannot bridge
            if dx * dx + dy * dy + dz * dz <= (tolerance + 1.0) ** 2 and distance_to(p, x, y, z) <= tolerance:
                return description
        return None


class TouchingBlockType:
    def __init__(self, spec: Handler):
        self.blocks = [(block_names(b), b.attrs.get("description", "")) for b in spec.all("Block")]

    def check(self, m: "Mission") -> str | None:
        for _, _, _, state in m.touching():
            for names, description in self.blocks:
                if state.name in names:
                    return description
        return None


SERVER_QUITS = {"ServerQuitFromTimeUp": TimeUp}

AGENT_QUITS = {
    "AgentQuitFromTimeUp": TimeUp,
    "AgentQuitFromReachingPosition": ReachingPosition,
    "AgentQuitFromTouchingBlockType": TouchingBlockType,
}


def build_quits(spec: MissionSpec) -> list:
    quits: list = [SERVER_QUITS[h.tag](h) for h in spec.server_quits if h.tag in SERVER_QUITS]
    quits += [AGENT_QUITS[h.tag](h) for h in spec.agent.handlers if h.tag in AGENT_QUITS]
    return quits
