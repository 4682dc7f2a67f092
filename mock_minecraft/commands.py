"""Malmo's command handlers: which verbs a mission enables and what each does to the world.

As in Malmo's ``CommandBase``, a line is split once at the first space, the verb is lower-cased,
the handler's allow/deny list is checked with that lower-cased verb (so a list entry spelt
``setYaw`` never matches, a Malmo quirk kept here), and the handlers of the AgentHandlers section
are tried in document order until one handles the line. Numbers are read as Java floats.
Commands no enabled handler takes are ignored, as Malmo ignores them.
"""

from __future__ import annotations

import logging
import math
import re
from functools import lru_cache
from typing import TYPE_CHECKING

from mock_minecraft.jsonfmt import to_float32
from mock_minecraft.mission import AgentSpec, Handler
from mock_minecraft.physics import offset

if TYPE_CHECKING:
    from mock_minecraft.simulation import Mission

log = logging.getLogger("mock_minecraft.commands")


_JAVA_FLOAT = re.compile(
    r"(?P<sign>[+-]?)(?:(?P<special>NaN|Infinity)"
    r"|(?:(?P<dec>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<hex>0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)[pP][+-]?\d+))[fFdD]?)")
_JAVA_BLANKS = "".join(chr(c) for c in range(33))       # what String.trim() removes


_PLAIN_DIGITS = "0123456789.-"


@lru_cache(maxsize=8192)      # an agent sends the same few hundred values tick after tick
def java_float(text: str) -> float:
    """``Float.valueOf``: Java's syntax (``NaN``, ``Infinity``, decimal or hex, an optional f/F/d/D,
    blanks around); ValueError if it is not a number. Out of float range -> +-Infinity, as Java."""
    if text and not text.strip(_PLAIN_DIGITS):      # plain decimals (every tp and setYaw): as Python reads them
        try:
            return to_float32(float(text))
        except ValueError:
            pass                                    # "1.2.3", "-", "."...: Java's rules below decide
    match = _JAVA_FLOAT.fullmatch(text.strip(_JAVA_BLANKS))
    if match is None:
        raise ValueError(text)
    if match["special"]:
        value = math.nan if match["special"] == "NaN" else math.inf
    elif match["hex"]:
        value = float.fromhex(match["hex"])
    else:
        value = float(match["dec"])
    return to_float32(-value if match["sign"] == "-" else value)


def clamp(value: float) -> float:
    """Malmo's clamp to [-1, 1] (an infinity becomes +-1; NaN is for the caller to refuse)."""
    return -1.0 if value < -1.0 else (1.0 if value > 1.0 else value)


def sign(value: float) -> int:
    return 1 if value > 0 else (-1 if value < 0 else 0)


class CommandHandler:
    """One command section of AgentHandlers with its ModifierList."""
    verbs: frozenset[str] = frozenset()

    def __init__(self, spec: Handler):
        self.spec = spec
        self.allow: list[str] | None = None
        self.deny: list[str] | None = None
        modifiers = spec.child("ModifierList")
        if modifiers is not None:
            listed = [c.text for c in modifiers.all("command")]
            if modifiers.attrs.get("type", "deny-list").lower() == "deny-list":
                self.deny = listed
            else:
                self.allow = listed

    def allowed(self, verb: str) -> bool:
        if self.deny is not None and verb in self.deny:
            return False
        return self.allow is None or verb in self.allow

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        raise NotImplementedError


class ContinuousMovement(CommandHandler):
    """``move``/``strafe``/``turn``/``pitch`` in [-1, 1], ``jump``/``crouch`` held 1|0."""
    verbs = frozenset({"move", "strafe", "pitch", "turn", "jump", "crouch", "attack", "use"})

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        player = mission.player
        if verb in ("attack", "use"):
            return True                      # a key press: nothing to hit or use in the mock
        if verb == "jump":
            player.jump_held = parameter.lower() == "1"
        elif verb == "crouch":
            player.sneaking = parameter.lower() == "1"
        else:
            value = java_float(parameter)
            if math.isnan(value):
                # Malmo would pass NaN on and the player's position would become NaN.
                log.warning("ignored %s %r: NaN", verb, parameter)
                return True
            value = clamp(value)
            if verb == "move":
                player.set_target_velocity(value)
            elif verb == "strafe":
                player.move_strafe = -value
            elif verb == "turn":
                player.yaw_scale = value
            else:
                player.pitch_scale = value
        return True


_DISCRETE_COMPASS = {"movenorth": (0, -1), "movesouth": (0, 1), "moveeast": (1, 0), "movewest": (-1, 0),
                     "jumpnorth": (0, -1), "jumpsouth": (0, 1), "jumpeast": (1, 0), "jumpwest": (-1, 0)}
_DIRECTION_STEP = {0: (0, 1), 1: (-1, 0), 2: (0, -1), 3: (1, 0)}     # facing index -> (dx, dz)


def facing_index(yaw: float) -> int:
    """Malmo's ``(int)((yaw + 45) / 90)`` mod 4 (the cast truncates toward zero)."""
    return (int((yaw + 45.0) / 90.0) + 4) % 4


class DiscreteMovement(CommandHandler):
    """One-block moves and 90-degree turns (``DiscreteMovementCommandsImplementation``)."""
    verbs = frozenset({"move", "jumpmove", "strafe", "jumpstrafe", "turn", "movenorth", "movesouth",
                       "moveeast", "movewest", "jumpnorth", "jumpsouth", "jumpeast", "jumpwest",
                       "jump", "look", "attack", "use", "jumpuse"})

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        player = mission.player
        dx = dz = 0
        if verb in _DISCRETE_COMPASS:
            dx, dz = _DISCRETE_COMPASS[verb]
        elif verb in ("move", "jumpmove", "strafe", "jumpstrafe"):
            if not parameter:
                return False
            step = sign(java_float(parameter))
            direction = facing_index(player.yaw) + (1 if "strafe" in verb else 0)
            ux, uz = _DIRECTION_STEP[direction % 4]
            dx, dz = ux * step, uz * step
        elif verb == "turn":
            if not parameter:
                return False
            player.yaw = float((facing_index(player.yaw) + sign(java_float(parameter))) % 4 * 90)
            return True
        elif verb == "look":
            if not parameter:
                return False
            # Malmo adds 45 to the client's pitch unclamped; the server (FullStats) clamps it.
            player.pitch = to_float32(player.pitch + 45.0 * sign(java_float(parameter)))
            return True
        dy = 1 if verb.startswith("jump") else 0
        if self.spec.flag("autoJump", False) and dy == 0 and (dx or dz):
            if mission.world.collision_boxes(*offset(player.box, dx, 0, dz)):
                dy = 1                      # something is in the way: jump the move
        if dx or dy or dz:
            player.move_discrete(mission.world, dx, dy, dz)
            if self.spec.flag("autoFall", False):
                player.fall_to_ground(mission.world)
        return True


class AbsoluteMovement(CommandHandler):
    """``tp x y z``, ``tpx``/``tpy``/``tpz``, ``setYaw``, ``setPitch`` (values as Java floats)."""
    verbs = frozenset({"tpx", "tpy", "tpz", "tp", "setyaw", "setpitch"})

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        player, world = mission.player, mission.world
        if verb == "tp":
            coords = parameter.split(" ")
            if len(coords) != 3:
                return False
            values = [java_float(c) for c in coords]
        else:
            values = [java_float(parameter)]
        if not all(math.isfinite(v) for v in values):
            # Malmo would put the player at NaN or infinity; the mock keeps it where it is.
            log.warning("ignored %s %r: not a finite number", verb, parameter)
            return True
        if verb == "tp":
            player.teleport(world, *values)
        elif verb == "tpx":
            player.teleport(world, x=values[0])
        elif verb == "tpy":
            player.teleport(world, y=values[0])
        elif verb == "tpz":
            player.teleport(world, z=values[0])
        elif verb == "setyaw":
            player.yaw = values[0]
        else:
            # A teleport: the server's setPositionAndRotation clamps the pitch, and the client
            # takes the server's value.
            player.pitch = max(-90.0, min(90.0, values[0]))
        return True


def _slot(text: str) -> int | None:
    name, _, index = text.rpartition(":")
    if name and name.lower() != "inventory":
        return None                         # a container's slot: containers are not modelled
    return int(index) if index.strip().isdigit() else None


class InventoryCommands(CommandHandler):
    """``swapInventoryItems a b``, ``combineInventoryItems a b``, ``discardCurrentItem``, ``hotbar.N 1``."""
    verbs = frozenset({"swapinventoryitems", "combineinventoryitems", "discardcurrentitem"}
                      | {f"hotbar.{i}" for i in range(1, 10)})

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        inventory = mission.player.inventory
        if verb.startswith("hotbar."):
            if parameter.strip() == "1":
                inventory.select(int(verb[-1]) - 1)
            return True
        if verb == "discardcurrentitem":
            mission.drop_held_item()
            return True
        slots = parameter.split()
        if len(slots) != 2:
            return False
        a, b = _slot(slots[0]), _slot(slots[1])
        if a is None or b is None:
            return False
        if verb == "swapinventoryitems":
            inventory.swap(a, b)
        else:
            inventory.combine(a, b)
        return True


class ChatCommands(CommandHandler):
    verbs = frozenset({"chat"})

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        log.debug("chat: %s", parameter)
        return True


class MissionQuitCommands(CommandHandler):
    verbs = frozenset({"quit"})

    def execute(self, verb: str, parameter: str, mission: "Mission") -> bool:
        mission.request_quit(self.spec.attrs.get("quitDescription", ""))
        return True


HANDLERS: dict[str, type[CommandHandler]] = {
    "ContinuousMovementCommands": ContinuousMovement,
    "DiscreteMovementCommands": DiscreteMovement,
    "AbsoluteMovementCommands": AbsoluteMovement,
    "InventoryCommands": InventoryCommands,
    "ChatCommands": ChatCommands,
    "MissionQuitCommands": MissionQuitCommands,
}


class CommandSet:
    """The enabled command handlers of one agent, in AgentHandlers order."""

    def __init__(self, agent: AgentSpec):
        self.handlers = [HANDLERS[h.tag](h) for h in agent.handlers if h.tag in HANDLERS]

    def execute(self, line: str, mission: "Mission") -> bool:
        """Run one command line; True if a handler took it."""
        if not line:
            return False
        verb, _, parameter = line.partition(" ")
        verb = verb.lower()
        for handler in self.handlers:
            if verb in handler.verbs and handler.allowed(verb):
                try:
                    if handler.execute(verb, parameter, mission):
                        return True
                except (ValueError, IndexError, ArithmeticError) as exc:
                    log.debug("ignored %r: bad parameter (%s)", line, exc)
                    return False
        return False
