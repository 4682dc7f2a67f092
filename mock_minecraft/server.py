"""The listening socket: one thread per connection, each a Session with its own world."""

from __future__ import annotations

import gc
import itertools
import logging
import socket
import threading
import time

from mock_minecraft.blocks import BlockRegistry
from mock_minecraft.framing import tune
from mock_minecraft.session import ServerContext, Session
from mock_minecraft.simulation import RunOptions
from mock_minecraft.tokens import TokenRegistry

log = logging.getLogger("mock_minecraft.server")

#: Pause after a failed ``accept`` before the next try.
ACCEPT_RETRY_SECONDS = 0.1


class MockServer:
    def __init__(self, host: str, port: int, options: RunOptions):
        self.host = host
        self.listener = socket.create_server((host, port), backlog=64)
        self.port = self.listener.getsockname()[1]
        self.context = ServerContext(BlockRegistry(), TokenRegistry(self.port), options)
        # What is loaded now (modules, block data) lives as long as the server: out of the
        # collector's way, so its full passes, which missions' many objects set off, stay short.
        gc.collect()
        gc.freeze()
        self._sessions: dict[Session, threading.Thread] = {}
        self._lock = threading.Lock()
        self._numbers = itertools.count(1)
        self._stopping = False

    def serve_forever(self) -> None:
        """Accept until ``request_stop``; every connection gets its own daemon thread."""
        o = self.context.options
        if o.free_clock is not None:
            clock = (f"free clock, start delay {o.free_clock.start_delay:g} s, "
                     f"tick jitter {o.free_clock.tick_jitter:g}")
        else:
            clock = f"{o.ticks_per_step} tick(s) per step" + (", realtime" if o.realtime else "")
        log.log(max(logging.INFO, log.getEffectiveLevel()), "listening on %s:%d (%s, lag %d)",
                self.host, self.port, clock, o.lag)
        failures = 0
        while not self._stopping:
            try:
                conn, address = self.listener.accept()
            except OSError as exc:
                if self._stopping:
                    break
                # Out of file descriptors (EMFILE), a connection reset while queued, ...: the
                # server goes on; one line when accepting starts failing, one when it recovers.
                if not failures:
                    log.error("accept failed: %s; retrying every %.1f s", exc, ACCEPT_RETRY_SECONDS)
                failures += 1
                time.sleep(ACCEPT_RETRY_SECONDS)
                continue
            if failures:
                log.warning("accepting connections again after %d failed attempts", failures)
                failures = 0
            self._start_session(conn, address)

    def _start_session(self, conn: socket.socket, address: tuple) -> None:
        session = None
        try:
            tune(conn)
            session = Session(conn, f"{address[0]}:{address[1]}", next(self._numbers), self.context)
            thread = threading.Thread(target=self._run, args=(session,), name=session.name, daemon=True)
            with self._lock:
                self._sessions[session] = thread
            thread.start()
        except (OSError, RuntimeError) as exc:        # RuntimeError: no thread could be started
            log.error("connection from %s:%s dropped: %s", address[0], address[1], exc)
            if session is not None:
                with self._lock:
                    self._sessions.pop(session, None)
            conn.close()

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
