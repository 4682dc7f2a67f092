"""The server-wide table of mission tokens ``experimentUID:role:reset`` that MalmoEnvServer keeps
(``initTokens``), shared by all connections: ``<Init>`` clears it, ``<Close>`` removes a token,
``<Find>`` looks one up (the port role N > 0 should join), and a role-0 MissionInit of a
multi-agent mission waits for the other roles to consume the previous reset's tokens.

Waits are Malmo's: up to 3 s on a condition that any connection's change wakes.
"""

from __future__ import annotations

import threading
import time

WAIT_SECONDS = 3.0


class TokenRegistry:
    def __init__(self, port: int):
        self.port = port
        self._tokens: dict[str, int] = {}
        self._changed = threading.Condition()

    def reset(self) -> None:
        with self._changed:
            self._tokens.clear()
            self._changed.notify_all()

    def discard(self, token: str) -> None:
        with self._changed:
            self._tokens.pop(token, None)
            self._changed.notify_all()

    def mission_started(self, experiment: str, role: int, reset: int, agent_count: int) -> None:
        """What ``notifyIntegrationServerStarted`` registers: this token and, for role 0, one
        for each other role of the same reset, all naming this server's port."""
        with self._changed:
            self._tokens[f"{experiment}:{role}:{reset}"] = self.port
            if role == 0:
                for other in range(1, agent_count):
                    self._tokens[f"{experiment}:{other}:{reset}"] = self.port
            self._changed.notify_all()

    def _wait_for(self, ready, wait: float) -> bool:
        deadline = time.monotonic() + wait
        while not ready():
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self._changed.wait(left)
        return True

    def others_consumed(self, experiment: str, reset: int, agent_count: int, wait: float = WAIT_SECONDS) -> bool:
        """Role 0: have roles 1..n-1 consumed their tokens of reset - 1? (waits up to 3 s)"""
        stale = [f"{experiment}:{i}:{reset - 1}" for i in range(1, agent_count)]
        with self._changed:
            return self._wait_for(lambda: not any(t in self._tokens for t in stale), wait)

    def find(self, experiment: str, role: int, reset: int, wait: float = WAIT_SECONDS) -> int:
        """``<Find>``: drop this role's previous token, then the port for this one (0 if none in 3 s)."""
        token = f"{experiment}:{role}:{reset}"
        with self._changed:
            self._tokens.pop(f"{experiment}:{role}:{reset - 1}", None)
            self._changed.notify_all()
            self._wait_for(lambda: token in self._tokens, wait)
            return self._tokens.get(token, 0)
