"""The sweep's one scheduler: which trial goes to which worker, retries, time-outs, and workers
replaced, the same whatever runs the workers.

An :class:`Executor` (local processes: :mod:`.local_executor`; Ray actors: :mod:`.ray_executor`)
only starts a worker, gives it a trial, collects what comes back and kills or stops a worker.
Everything else is decided here, once:

- a trial that raised is retried ``experiment.retries`` times, then given up (stored as an error);
- a worker that dies (its process, its Ray actor or its Ray node) or whose trial overruns
  ``experiment.trial_timeout_s`` is killed and replaced by a fresh one, and its trial retried the same way;
- a worker whose backend is gone for good (:class:`~.worker.WorkerOut`: a Malmo client that cannot be
  reached) is taken out, and its trial goes to another one; when none is left the sweep stops.

Interrupted (a stop signal, or the caller closing the generator), every worker is stopped at once.
"""

from __future__ import annotations

import itertools
import logging
import time
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Protocol

from harness.config import Config
from harness.experiment.trial import TrialSpec
from harness.experiment.worker import TrialResult, WorkerOut
from harness.malmo.client import MalmoUnavailable

log = logging.getLogger(__name__)

#: How long one collect waits for a result before the scheduler looks at the clocks again.
POLL_S = 0.5


@dataclass(frozen=True)
class WorkerLost:
    """A worker is gone without a result: its process or actor died, or its node did."""
    why: str


#: What a worker sends back: its trial's result, or why it can give no more.
Event = TrialResult | WorkerOut | WorkerLost


class Executor(Protocol):
    """Runs workers (each a :class:`~.worker.TrialWorker` with its own backend) somewhere."""

    def start(self, wid: int, address: str | None) -> None:
        """Start worker ``wid`` on the given Malmo client (None: it starts its own mock server)."""

    def give(self, wid: int, spec: TrialSpec) -> None:
        """Hand worker ``wid`` (idle) one trial."""

    def collect(self, timeout: float) -> list[tuple[int, Event]]:
        """What came back within ``timeout`` seconds: (worker, event) pairs, maybe none."""

    def kill(self, wid: int) -> None:
        """End worker ``wid`` at once (its trial is dropped); nothing of it is collected after."""

    def stop(self, wid: int) -> None:
        """End idle worker ``wid`` cleanly (it stops its mock server)."""

    def shutdown(self, now: bool) -> None:
        """End every worker left: cleanly after the sweep, at once when ``now`` (interrupted)."""


@dataclass
class _Pending:
    spec: TrialSpec
    attempt: int = 1


@dataclass
class _Slot:
    """The scheduler's view of one worker: its backend and the trial it runs since when."""
    address: str | None
    current: _Pending | None = None
    since: float = 0.0


def schedule(executor: Executor, cfg: Config, todo: list[TrialSpec],
             addresses: list[str | None]) -> Iterator[tuple[TrialSpec, int, TrialResult]]:
    """Run ``todo`` on one worker per address; yields (trial, attempts, result) for every trial
    done, or given up after its retries."""
    pending = deque(_Pending(s) for s in todo)
    slots: dict[int, _Slot] = {}
    ids = itertools.count()
    timeout = cfg.experiment.trial_timeout_s

    def start(address: str | None) -> None:
        wid = next(ids)
        slots[wid] = _Slot(address)
        executor.start(wid, address)

    def finished(item: _Pending, result: TrialResult) -> Iterator[tuple[TrialSpec, int, TrialResult]]:
        if result.status == "done" or item.attempt > cfg.experiment.retries:
            yield item.spec, item.attempt, result
        else:
            pending.appendleft(_Pending(item.spec, item.attempt + 1))

    def replace(wid: int, why: str) -> Iterator[tuple[TrialSpec, int, TrialResult]]:
        log.error("%s; starting a new worker", why)
        executor.kill(wid)
        slot = slots.pop(wid)
        start(slot.address)
        if slot.current is not None:
            yield from finished(slot.current, TrialResult("error", error=why, backend_failed=True))

    try:
        for address in addresses:
            start(address)
        while pending or any(s.current for s in slots.values()):
            if not slots:
                raise MalmoUnavailable("every worker was taken out (no backend answers; see the log lines above); "
                                       "the finished trials are stored: run the same command again to resume")
            for wid, slot in slots.items():
                if slot.current is None and pending:
                    slot.current, slot.since = pending.popleft(), time.monotonic()
                    executor.give(wid, slot.current.spec)
            for wid, event in executor.collect(POLL_S):
                slot = slots.get(wid)
                if slot is None:                   # a worker already killed or taken out
                    continue
                if isinstance(event, WorkerLost):
                    yield from replace(wid, f"worker {wid} {event.why}")
                    continue
                item, slot.current = slot.current, None
                if isinstance(event, WorkerOut):
                    log.warning("worker %d taken out: %s", wid, event)
                    executor.stop(wid)
                    del slots[wid]
                    if item is not None:
                        pending.appendleft(item)          # not the trial's fault: not an attempt
                elif item is not None:
                    yield from finished(item, event)
            now = time.monotonic()
            for wid, slot in list(slots.items()):
                if slot.current is not None and now - slot.since > timeout:
                    yield from replace(wid, f"worker {wid} overran experiment.trial_timeout_s ({timeout:g} s)")
    except BaseException:            # interrupted (or closed early): nothing more is wanted from them
        executor.shutdown(now=True)
        raise
    executor.shutdown(now=False)
