"""How a harness process ends: the same way for every stop signal, and never after its parent.

- :func:`handle_signals` (a command's process): SIGINT, SIGTERM and SIGHUP raise
  :class:`Interrupted` in the main thread (outside finalisers, where it would be lost), as
  Python's own SIGINT handler raises KeyboardInterrupt, so the cleanup that runs for Ctrl-C (``finally`` and ``with`` blocks that stop
  mock servers and workers) runs for the others too, and the command exits 128 + the signal's
  number. A second signal cuts that cleanup short; the watches below still stop every child.
- :func:`exit_on_signals` (a sweep's worker process): SIGTERM and SIGHUP stop the worker's own
  children and end it at once; SIGINT is left to the driver, which a Ctrl-C at the terminal
  reaches too.
- :func:`handlers_kept`: the stop signals' handlers restored after a library call that installs
  its own (``ray.init``).
- :func:`watch_parent`: a daemon thread that sends this process SIGTERM once the process that
  started it is gone (killed with ``kill -9``, say): worker processes, and through
  ``python -m mock_minecraft --parent-pid`` every mock server, stop by themselves within a second.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import FrameType

log = logging.getLogger(__name__)

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
#: How often a child checks that its parent is still there, and how long it then gives its own
#: cleanup before it exits regardless.
PARENT_POLL_S = 0.5
CLEANUP_GRACE_S = 5.0


class Interrupted(KeyboardInterrupt):
    """A stop signal arrived; ``hint`` says what the user can do next (e.g. how to resume)."""

    def __init__(self, signum: int = signal.SIGINT, hint: str = ""):
        super().__init__(signal.Signals(signum).name)
        self.signum, self.hint = int(signum), hint

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    def with_hint(self, hint: str) -> Interrupted:
        return Interrupted(self.signum, hint)


#: How long a stop signal that came during a finaliser waits before it is raised again.
REDELIVER_S = 0.05


def handle_signals() -> None:
    """From now on, the stop signals raise :class:`Interrupted` in the main thread. A signal that
    comes while a finaliser (``__del__``) runs is raised again a moment later: Python prints and
    drops an exception raised there, and the command would go on as if nothing had come."""
    def interrupt(signum: int, frame: FrameType | None) -> None:
        if _in_finaliser(frame):
            threading.Timer(REDELIVER_S, signal.pthread_kill, (threading.main_thread().ident, signum)).start()
            return
        raise Interrupted(signum)

    for s in STOP_SIGNALS:
        signal.signal(s, interrupt)


def _in_finaliser(frame: FrameType | None) -> bool:
    while frame is not None:
        if frame.f_code.co_name == "__del__":
            return True
        frame = frame.f_back
    return False


def exit_on_signals(stop_children: Callable[[], None]) -> None:
    """SIGTERM and SIGHUP: ``stop_children()``, then exit at once (nothing this process holds
    needs saving: its parent has its results); SIGINT is ignored."""
    def leave(signum: int, _frame: object) -> None:
        try:
            stop_children()
        finally:
            os._exit(128 + signum)

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for s in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, leave)


@contextmanager
def stop_signals() -> Iterator[None]:
    """:func:`handle_signals` for the block; the handlers before it are back afterwards (a
    command run inside another program, a test say, leaves its handlers as they were)."""
    with handlers_kept():
        handle_signals()
        yield


@contextmanager
def handlers_kept() -> Iterator[None]:
    """The stop signals' handlers after the block as they were before it (a library that puts in
    its own, as ``ray.init`` does for SIGTERM, would end the process without its cleanup)."""
    kept = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        if threading.current_thread() is threading.main_thread():
            for s, handler in kept.items():
                if handler is not None:
                    signal.signal(s, handler)


def interrupted(exc: BaseException) -> Interrupted:
    """``exc`` (an :class:`Interrupted`, or the plain KeyboardInterrupt of Python's own SIGINT handler)
    as an :class:`Interrupted`."""
    return exc if isinstance(exc, Interrupted) else Interrupted(signal.SIGINT)


def watch_parent(parent_pid: int) -> threading.Thread:
    """Stop this process (SIGTERM to itself, then a hard exit after :data:`CLEANUP_GRACE_S`) once
    ``parent_pid`` is no longer its parent: the parent died and the process was re-parented."""
    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_S)
        log.warning("process %d, which started this one, is gone: stopping", parent_pid)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(CLEANUP_GRACE_S)
        os._exit(128 + signal.SIGTERM)

    thread = threading.Thread(target=watch, name=f"watch-parent-{parent_pid}", daemon=True)
    thread.start()
    return thread
