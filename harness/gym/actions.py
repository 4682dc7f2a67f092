"""The action space of a mission, and each action as the command lines one Step sends.

The mapping (``clt_world/data/gym_spaces.yaml``):

- ContinuousMovementCommands -> a ``Box`` in [-1, 1], one coordinate per verb the mission lets
  through (move, strafe, pitch, turn as values; jump, crouch, attack, use on while > 0);
- the handlers with argument-free commands (DiscreteMovementCommands, InventoryCommands'
  hotbar keys, MissionQuitCommands) -> one ``Discrete``: index 0 sends nothing, index i the
  i-th command the mission lets through;
- both -> a ``Dict`` of ``continuous`` and ``discrete``;
- an explicit ``actions`` list -> a ``Discrete`` over exactly those commands (any verb the mission
  takes, ``tp 10 4 5`` included).

A command is offered only where Malmo would carry it out: by the first handler, in AgentHandlers
order, that takes its verb and whose allow/deny list lets it through.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from harness.gym.handlers import MissionHandlers, handler_verbs, spaces_data

CONTINUOUS = "ContinuousMovementCommands"


class ActionError(ValueError):
    """An action list or handler choice the mission cannot carry out."""


def verb_of(line: str) -> str:
    return line.split(" ", 1)[0].lower()


@dataclass(frozen=True)
class ContinuousVerb:
    verb: str
    toggle: bool

    def command(self, value: float) -> str:
        if self.toggle:
            return f"{self.verb} {1 if value > 0 else 0}"
        return f"{self.verb} {min(max(float(value), -1.0), 1.0):.4g}"


class ActionMapping:
    """Actions -> commands for one mission's handlers."""

    def __init__(self, handlers: MissionHandlers, actions: Sequence[str] | None = None,
                 commands: Sequence[str] | None = None):
        self.handlers = handlers
        self.continuous: tuple[ContinuousVerb, ...] = ()
        self.discrete: tuple[str, ...] = ()
        self.explicit = actions is not None
        if actions is not None:
            self.discrete = tuple(self._checked(actions))
            self.space: spaces.Space = spaces.Discrete(len(self.discrete))
        else:
            chosen = self._chosen_handlers(commands)
            self.continuous = self._continuous_verbs(chosen)
            self.discrete = ("",) + self._discrete_commands(chosen)
            self.space = self._space()
        self._sent: dict[str, str] = {}

    # -- building ------------------------------------------------------------------------------
    def _checked(self, actions: Sequence[str]) -> list[str]:
        if not actions:
            raise ActionError("actions: the list is empty")
        for i, action in enumerate(actions):
            for line in filter(None, str(action).split("\n")):
                if self.handlers.handler_for(verb_of(line)) is None:
                    offered = ", ".join(h.tag for h in self.handlers.commands) or "none"
                    raise ActionError(f"actions[{i}] {action!r}: no command handler of the mission carries out "
                                      f"{verb_of(line)!r} (its command handlers: {offered})")
        return [str(a) for a in actions]

    def _chosen_handlers(self, commands: Sequence[str] | None) -> set[str]:
        present = {h.tag for h in self.handlers.commands}
        if commands is None:
            return present
        unknown = [c for c in commands if c not in present]
        if unknown:
            raise ActionError(f"commands: {', '.join(map(repr, unknown))} not among the mission's command handlers "
                              f"({', '.join(sorted(present)) or 'none'})")
        return set(commands)

    def _routed_to(self, verb: str, tag: str) -> bool:
        handler = self.handlers.handler_for(verb)
        return handler is not None and handler.tag == tag

    def _continuous_verbs(self, chosen: set[str]) -> tuple[ContinuousVerb, ...]:
        if CONTINUOUS not in chosen:
            return ()
        table = spaces_data()["continuous"]
        verbs = [ContinuousVerb(v, False) for v in table["analog"]] + [ContinuousVerb(v, True) for v in table["toggle"]]
        return tuple(v for v in verbs if self._routed_to(v.verb, CONTINUOUS))

    def _discrete_commands(self, chosen: set[str]) -> tuple[str, ...]:
        table = spaces_data()["discrete"]
        out = []
        for handler in self.handlers.commands:
            if handler.tag not in chosen:
                continue
            for command in table.get(handler.tag, ()):
                if all(self._routed_to(verb_of(line), handler.tag) for line in command.split("\n")):
                    out.append(command)
        return tuple(dict.fromkeys(out))

    def _space(self) -> spaces.Space:
        parts: dict[str, spaces.Space] = {}
        if self.continuous:
            parts["continuous"] = spaces.Box(-1.0, 1.0, (len(self.continuous),), np.float32)
        if len(self.discrete) > 1:
            parts["discrete"] = spaces.Discrete(len(self.discrete))
        if not parts:
            known = ", ".join(sorted(handler_verbs()))
            raise ActionError(f"the mission offers no command the action space maps (command handlers mapped: {known}); "
                              "name the commands in the env's actions list")
        return next(iter(parts.values())) if len(parts) == 1 else spaces.Dict(parts)

    # -- stepping ------------------------------------------------------------------------------
    def reset(self) -> None:
        """A new mission: Malmo starts every continuous command at 0."""
        self._sent = {v.verb: v.command(0.0) for v in self.continuous}

    def commands(self, action: Any) -> list[str]:
        """The command lines for one step."""
        if self.explicit:
            return self._lines(self.discrete[int(action)])
        if isinstance(self.space, spaces.Dict):
            return self._continuous(action["continuous"]) + self._lines(self.discrete[int(action["discrete"])])
        if self.continuous:
            return self._continuous(action)
        return self._lines(self.discrete[int(action)])

    def _continuous(self, values: Any) -> list[str]:
        out = []
        for verb, value in zip(self.continuous, np.asarray(values, dtype=np.float64).reshape(-1).tolist()):
            command = verb.command(value)
            if self._sent.get(verb.verb) != command:
                self._sent[verb.verb] = command
                out.append(command)
        return out

    @staticmethod
    def _lines(command: str) -> list[str]:
        return [line for line in command.split("\n") if line]

    def quits(self, lines: Sequence[str]) -> bool:
        """Whether these lines end the mission by the agent's own ``quit``."""
        return any(verb_of(line) == "quit" and self.handlers.handler_for("quit") is not None for line in lines)
