"""One running mission: its world, agent, items, handlers, and the game-tick loop.

The world stands still between Steps. A Step runs its commands, then advances
``ticks_per_step`` game ticks (20 per game second; real time passes only with ``realtime``),
then the observation describes the world after those ticks (with ``lag``, the server-side
producers' part of it ``lag`` ticks older).
Per tick: the player moves, items fall, the player picks items up, expired items despawn, time
advances, rewards accrue, then the quit producers are checked; the first that fires ends the
mission and the rest of the Step's ticks are not run.
"""

from __future__ import annotations

import logging
import math
import time
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass

from mock_minecraft.blocks import BlockRegistry
from mock_minecraft.clock import FreeClockOptions
from mock_minecraft.commands import HANDLERS as COMMAND_HANDLERS
from mock_minecraft.commands import CommandSet
from mock_minecraft.frames import BlackFrames
from mock_minecraft.inventory import item_stack
from mock_minecraft.items import DROPPED_PICKUP_DELAY, ItemStore
from mock_minecraft.jsonfmt import json_string
from mock_minecraft.mission import MissionSpec
from mock_minecraft.observations import PRODUCERS, build_producers
from mock_minecraft.player import EYE_HEIGHT, Player
from mock_minecraft.quits import AGENT_QUITS, SERVER_QUITS, build_quits
from mock_minecraft.rewards import REWARDS, build_rewards
from mock_minecraft.worldgen import FLAT_GROUND_INSTEAD, WorldBuilder

log = logging.getLogger("mock_minecraft.simulation")


#: ServerHandlers the mock acts on (the world generator aside). ServerQuitWhenAnyAgentFinishes
#: holds by construction: each connection's world has one agent, whose quit ends the mission.
SERVER_HANDLERS = {"FlatWorldGenerator", "DrawingDecorator", "ServerQuitWhenAnyAgentFinishes", *SERVER_QUITS}
#: AgentHandlers the mock acts on.
AGENT_HANDLERS = {"VideoProducer", *PRODUCERS, *COMMAND_HANDLERS, *AGENT_QUITS, *REWARDS}


def not_simulated(spec: MissionSpec) -> list[str]:
    """The handlers and draw objects of a mission that the mock accepts but does not simulate,
    in document order, each once (``DrawEntity x3`` for repeats)."""
    names: Counter[str] = Counter()
    for h in spec.server_handlers:
        if h.tag in FLAT_GROUND_INSTEAD:
            names[f"{h.tag} (flat ground instead)"] += 1
        elif h.tag not in SERVER_HANDLERS:
            names[h.tag] += 1
    for tag, n in Counter(obj.tag for obj in spec.drawing).items():
        if not WorldBuilder.draws(tag):
            names[tag] += n
    for h in spec.agent.handlers:
        if h.tag not in AGENT_HANDLERS:
            names[h.tag] += 1
    return [name if n == 1 else f"{name} x{n}" for name, n in names.items()]


@dataclass(frozen=True)
class RunOptions:
    ticks_per_step: int = 1
    lag: int = 0
    realtime: bool = False
    #: Microseconds a connection polls for the next request before it blocks (framing.py).
    spin_us: int = 200
    #: Seconds a new connection has to send its hello before it is closed (0: wait for ever).
    hello_timeout: float = 30.0
    #: Refuse missions with anything :func:`not_simulated` names, instead of running them.
    strict: bool = False
    #: The world runs on the wall clock (clock.py) instead of one Step at a time; None: stepped.
    free_clock: FreeClockOptions | None = None


class Mission:
    def __init__(self, spec: MissionSpec, registry: BlockRegistry, options: RunOptions, seed: str = "",
                 clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep):
        self.spec = spec
        self.options = options
        self._clock, self._sleep = clock, sleep   # real time, for --realtime pacing only
        self.items = ItemStore(seed)
        self.world = WorldBuilder(registry).build(spec.generator, spec.drawing, self.items, spec.world_key)
        agent = spec.agent
        self.player = self._place_player()
        self.player_name_json = json_string(agent.name)
        self._fill_inventory()
        self.commands = CommandSet(agent)
        self.producers = build_producers(agent)
        self.quits = build_quits(spec)
        self.rewards = build_rewards(agent)
        self.frames = BlackFrames(*agent.video)
        self.not_simulated = not_simulated(spec)
        self.tick = 0
        self.world_time = spec.start_time or 0
        self.total_time = 0
        self.reward = 0.0
        self.ended: str | None = None
        self._quit_request: str | None = None
        self._touching: list | None = None
        #: With ``lag``: the server-side producers' fragments of the last lag + 1 ticks.
        self._history: deque[list[str]] = deque(maxlen=options.lag + 1)
        self._next_tick_at = 0.0
        if options.lag:
            self._history.append(self._server_fragments())

    # -- setup ------------------------------------------------------------------------------------
    def _place_player(self) -> Player:
        agent = self.spec.agent
        turn_speed = 180.0
        continuous = agent.handler("ContinuousMovementCommands")
        if continuous is not None:
            turn_speed = continuous.number("turnSpeedDegs", 180.0)
        spot = agent.placement
        if spot is None:
            x, y, z, yaw, pitch = 0.5, self.world.top_solid_y(0, 0) + 1.0, 0.5, 0.0, 0.0
        else:
            x, y, z, yaw, pitch = spot.x, spot.y, spot.z, spot.yaw, spot.pitch
        player = Player(agent.name, x, y, z, yaw, pitch, turn_speed, creative=agent.mode == "Creative")
        player.settle(self.world)
        return player

    def _fill_inventory(self) -> None:
        """AgentStart/Inventory: each object into its slot (or the first free one)."""
        for obj in self.spec.agent.inventory:
            stack = item_stack(obj.attrs.get("type", ""), obj.integer("quantity", 1),
                               obj.attrs.get("colour"), obj.attrs.get("variant"))
            if "slot" in obj.attrs:
                self.player.inventory.put(obj.integer("slot"), stack)
            else:
                self.player.inventory.add(stack)

    # -- what handlers call -------------------------------------------------------------------------
    def request_quit(self, description: str) -> None:
        self._quit_request = description

    def touching(self) -> list:
        """The blocks the player touches this tick (computed once per tick, on demand)."""
        if self._touching is None:
            self._touching = self.world.touching(*self.player.box)
        return self._touching

    def drop_held_item(self) -> None:
        """discardCurrentItem: the held stack flies out in front of the player (pickup delay 40)."""
        stack = self.player.inventory.take_current()
        if stack is None:
            return
        p = self.player
        yaw, pitch = math.radians(p.yaw), math.radians(p.server_pitch)      # the server drops it
        motion = (-math.sin(yaw) * math.cos(pitch) * 0.3, -math.sin(pitch) * 0.3 + 0.1,
                  math.cos(yaw) * math.cos(pitch) * 0.3)
        self.items.spawn(stack, p.x, p.y + EYE_HEIGHT - 0.3, p.z, self.tick, DROPPED_PICKUP_DELAY, motion)

    # -- running ----------------------------------------------------------------------------------
    def step(self, actions: str) -> str:
        """Run one Step's commands and ticks; returns the observation JSON ("" if none)."""
        self.execute(actions)
        for _ in range(self.options.ticks_per_step):
            if self.ended is not None:
                break
            self._pace()
            self._tick()
        return self.observation()

    def execute(self, actions: str) -> None:
        """One Step's commands (``\n``-separated), acting from the next tick on."""
        for line in actions.split("\n"):
            if line and self.commands.execute(line, self):
                for producer in self.rewards:
                    self.reward += producer.per_command()

    def advance_tick(self) -> None:
        """One game tick, as the free clock (clock.py) runs them."""
        self._tick()

    def _pace(self) -> None:
        if not self.options.realtime:
            return
        now = self._clock()
        self._next_tick_at = max(self._next_tick_at, now) + self.spec.ms_per_tick / 1000.0
        delay = self._next_tick_at - now
        if delay > 0:
            self._sleep(delay)

    def _tick(self) -> None:
        self.tick += 1
        self._touching = None
        world = self.world
        player = self.player
        player.tick(world)
        self.items.tick(world, self.tick)
        self._pick_up()
        self.total_time += 1
        if self.spec.time_passes:
            self.world_time += 1
        for producer in self.rewards:
            self.reward += producer.per_tick(self)
        if self.options.lag:
            self._history.append(self._server_fragments())
        if self._quit_request is not None:
            self.end(self._quit_request)
            return
        for quit_producer in self.quits:
            description = quit_producer.check(self)
            if description is not None:
                self.end(description)
                return

    def _pick_up(self) -> None:
        """Items whose box meets the player's box grown by (1.0, 0.5, 1.0), once their delay is over."""
        b = self.player.box
        x0, y0, z0, x1, y1, z1 = b[0] - 1.0, b[1] - 0.5, b[2] - 1.0, b[3] + 1.0, b[4] + 0.5, b[5] + 1.0
        touched = [item for item in self.items.near(x0, x1, z0, z1)
                   if item.box[3] > x0 and item.box[0] < x1 and item.box[4] > y0 and item.box[1] < y1
                   and item.box[5] > z0 and item.box[2] < z1 and self.tick >= item.pickable_at]
        touched.sort(key=lambda item: item.seq)
        inventory = self.player.inventory
        for item in touched:
            taken = inventory.add(item.stack)
            if taken == item.stack.count or self.player.creative:
                self.items.remove(item)
            elif taken:
                item.stack.count -= taken
                item.json_changed()

    def end(self, description: str) -> None:
        if self.ended is None:
            self.ended = description
            for producer in self.rewards:
                self.reward += producer.at_end(description)

    def take_reward(self) -> float:
        reward, self.reward = self.reward, 0.0
        return reward

    # -- observations -------------------------------------------------------------------------------
    def _observe(self) -> str:
        parts: list[str] = []
        for producer in self.producers:
            producer.write(parts, self)
        return "{" + ",".join(parts) + "}" if parts else ""

    def _server_fragments(self) -> list[str]:
        """What each server-side producer (FullStats, Grid, FullInventory) writes now."""
        fragments = []
        for producer in self.producers:
            if producer.server_side:
                parts: list[str] = []
                producer.write(parts, self)
                fragments.append(",".join(parts))
        return fragments

    def observation(self) -> str:
        """The JSON the next reply carries: the current world's; with ``lag``, the server-side
        producers' keys are ``lag`` ticks old (the first tick's until then), as in Malmo, where
        they come from the server a tick or more late, while NearbyEntities is the client's own."""
        if not self.options.lag:
            return self._observe()
        lagged = iter(self._history[0])
        parts: list[str] = []
        for producer in self.producers:
            if producer.server_side:
                fragment = next(lagged)
                if fragment:
                    parts.append(fragment)
            else:
                producer.write(parts, self)
        return "{" + ",".join(parts) + "}" if parts else ""
