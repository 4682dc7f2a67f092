"""Observation producers: each writes its keys of Malmo's observation JSON, in Malmo's key order.

Producers run in AgentHandlers order and append ``"key":value`` fragments to one flat object, as
``ObservationFromComposite`` does. Fragments that rarely change (the grid while the agent stays in
one block, the inventory, resting items) are cached, so a step costs little more than formatting
the agent's own numbers.
"""

from __future__ import annotations

from math import floor, fmod
from typing import TYPE_CHECKING

from mock_minecraft.jsonfmt import java_double, java_float, json_string, to_float32
from mock_minecraft.mission import AgentSpec, Handler

if TYPE_CHECKING:
    from mock_minecraft.simulation import Mission


def position_json(p) -> tuple[str, str, str]:
    """The player's x, y and z as Java prints them, worked out once for the several producers
    that write them into one observation (until the player's box moves)."""
    box = p.box
    key = (box[0], box[1], box[2], box[3], box[5])
    cached = p.position_json
    if cached is None or cached[0] != key:
        cached = p.position_json = (key, (java_double(p.x), java_double(p.y), java_double(p.z)))
    return cached[1]


class FullStats:
    """ObservationFromFullStats: all 20 keys; the counters the mock has no cause for are constant."""
    #: Computed by Minecraft's server and relayed to the client: what ``--lag`` delays.
    server_side = True

    def __init__(self, spec: Handler, agent: AgentSpec):
        self.name = json_string(agent.name)

    def write(self, parts: list[str], m: "Mission") -> None:
        p = m.player
        xs, ys, zs = position_json(p)
        parts.append(
            f'"DistanceTravelled":{p.distance_travelled_cm},"TimeAlive":{p.time_alive},"MobsKilled":0,'
            f'"PlayersKilled":0,"DamageTaken":0,"DamageDealt":0,"Life":20.0,"Score":0,"Food":20,"XP":0,'
            f'"IsAlive":true,"Air":300,"Name":{self.name},"XPos":{xs},'
            f'"YPos":{ys},"ZPos":{zs},"Pitch":{java_float(p.server_pitch)},'
            f'"Yaw":{java_float(to_float32(fmod(p.yaw, 360.0)))},"WorldTime":{m.world_time},'
            f'"TotalTime":{m.total_time}')


class NearbyEntities:
    """ObservationFromNearbyEntities: per Range, the agent and the items strictly inside it.

    Keeps Malmo's key-name quirk: the k-th range that fires this tick is published under the
    k-th range's name, which differs only when update frequencies differ.

    Firing follows Malmo's counter: its call number is the tick + 1 (the tick-0 JSON is its first
    call) and range i fires when ``call - last_fired[i] >= update_frequency``, ``last_fired``
    starting at 0; so a range of frequency N first fires on call N (frequency 1: the first JSON).
    Computed on the client in Malmo, so ``--lag`` does not delay it.
    """
    server_side = False

    def __init__(self, spec: Handler, agent: AgentSpec):
        self.ranges = [(r.attrs["name"], r.number("xrange"), r.number("yrange"), r.number("zrange"),
                        r.integer("update_frequency", 1)) for r in spec.all("Range")]
        self.keys = [json_string(r[0]) for r in self.ranges]
        self.last_fired = [0] * len(self.ranges)

    def write(self, parts: list[str], m: "Mission") -> None:
        p = m.player
        px, py, pz = p.x, p.y, p.z
        agent = None
        fired = 0
        call = m.tick + 1
        for i, (_, xr, yr, zr, every) in enumerate(self.ranges):
            if call - self.last_fired[i] < every:
                continue
            self.last_fired[i] = call
            if agent is None:
                agent = self._agent(m)
            found = [item for item in m.items.near(px - xr, px + xr, pz - zr, pz + zr)
                     if abs(item.x - px) < xr and abs(item.y - py) < yr and abs(item.z - pz) < zr]
            found.sort(key=lambda item: item.seq)
            parts.append(f"{self.keys[fired]}:[{agent}" + "".join("," + item.json() for item in found) + "]")
            fired += 1

    @staticmethod
    def _agent(m: "Mission") -> str:
        p = m.player
        mx, my, mz = p.motion
        xs, ys, zs = position_json(p)
        return (f'{{"yaw":{java_float(p.yaw)},"x":{xs},"y":{ys},'
                f'"z":{zs},"pitch":{java_float(p.pitch)},"id":"{p.uuid}",'
                f'"motionX":{java_double(mx)},"motionY":{java_double(my)},"motionZ":{java_double(mz)},'
                f'"life":20.0,"name":{m.player_name_json}}}')


class Grid:
    """ObservationFromGrid: block names x fastest, then z, then y; bounds inclusive."""
    server_side = True

    def __init__(self, spec: Handler, agent: AgentSpec):
        self.grids = []
        for g in spec.all("Grid"):
            lo, hi = g.child("min"), g.child("max")
            bounds = tuple(int(h.number(a)) for h in (lo, hi) for a in ("x", "y", "z"))
            self.grids.append((json_string(g.attrs["name"]), bounds, g.flag("absoluteCoords", False)))
        self._cache: list[tuple[object, str] | None] = [None] * len(self.grids)
        self._quoted: list[str] = []

    def write(self, parts: list[str], m: "Mission") -> None:
        p = m.player
        here = (floor(p.x), floor(p.y), floor(p.z))
        for i, (key, bounds, absolute) in enumerate(self.grids):
            cache_key = (None if absolute else here, m.world.version)
            cached = self._cache[i]
            if cached is None or cached[0] != cache_key:
                cached = (cache_key, f"{key}:[{self._names(m, bounds, (0, 0, 0) if absolute else here)}]")
                self._cache[i] = cached
            parts.append(cached[1])

    def _names(self, m: "Mission", bounds: tuple[int, ...], origin: tuple[int, int, int]) -> str:
        x0, y0, z0, x1, y1, z1 = bounds
        ox, oy, oz = origin
        world = m.world
        quoted = self._quoted
        states = world.states
        while len(quoted) < len(states):
            quoted.append(json_string(states[len(quoted)].name))
        ids = world.box_states(ox + x0, ox + x1, oy + y0, oy + y1, oz + z0, oz + z1)
        return ",".join(map(quoted.__getitem__, ids))


class FullInventory:
    """ObservationFromFullInventory (flat by default: 41 slots, empty ones as air/0)."""
    server_side = True

    def __init__(self, spec: Handler, agent: AgentSpec):
        self.flat = spec.flag("flat", True)

    def write(self, parts: list[str], m: "Mission") -> None:
        parts.append(m.player.inventory.json_fragment(self.flat))


PRODUCERS = {
    "ObservationFromFullStats": FullStats,
    "ObservationFromNearbyEntities": NearbyEntities,
    "ObservationFromGrid": Grid,
    "ObservationFromFullInventory": FullInventory,
}


def build_producers(agent: AgentSpec) -> list:
    """The mission's producers in AgentHandlers order (the others are named in the mission's
    "not simulated" log line)."""
    return [PRODUCERS[h.tag](h, agent) for h in agent.handlers if h.tag in PRODUCERS]
