"""The listening socket: one thread per connection, each a Session with its own world."""

from __future__ import annotations

import itertools
import logging
import socket
import threading

from mock_minecraft.blocks import BlockRegistry
from mock_minecraft.framing import tune
from mock_minecraft.session import ServerContext, Session
from mock_minecraft.simulation import RunOptions
from mock_minecraft.tokens import TokenRegistry

log = logging.getLogger("mock_minecraft.server")


class MockServer:
    def __init__(self, host: str, port: int, options: RunOptions):
        self.host = host
        self.listener = socket.create_server((host, port), backlog=64)
        self.port = self.listener.getsockname()[1]
        self.context = ServerContext(BlockRegistry(), TokenRegistry(self.port), options)
        self._sessions: dict[Session, threading.Thread] = {}
        self._lock = threading.Lock()
        self._numbers = itertools.count(1)
        self._stopping = False

    def serve_forever(self) -> None:
        """Accept until ``request_stop``; every connection gets its own daemon thread."""
        log.log(max(logging.INFO, log.getEffectiveLevel()), "listening on %s:%d", self.host, self.port)
        while not self._stopping:
            try:
                conn, address = self.listener.accept()
            except OSError:
                if self._stopping:
                    break
                raise
            tune(conn)
            session = Session(conn, f"{address[0]}:{address[1]}", next(self._numbers), self.context)
            thread = threading.Thread(target=self._run, args=(session,), name=session.name, daemon=True)
            with self._lock:
                self._sessions[session] = thread
            thread.start()

    def _run(self, session: Session) -> None:
        try:
            session.run()
        finally:
            with self._lock:
                self._sessions.pop(session, None)

    def request_stop(self) -> None:
        """Make ``serve_forever`` return; safe in a signal handler (no locks, never raises).
        Shutting the listener down wakes a blocked ``accept``."""
        self._stopping = True
        try:
            self.listener.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass

    def stop(self, wait: float = 2.0) -> None:
        """Stop accepting, drop every connection and give their threads ``wait`` s to log it."""
        self._stopping = True
        try:
            self.listener.close()
        except OSError:
            pass
        with self._lock:
            sessions = list(self._sessions.items())
        for session, _ in sessions:
            session.abort()
        for _, thread in sessions:
            thread.join(wait / max(len(sessions), 1))
