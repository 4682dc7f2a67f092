"""The ``local`` executor: each worker a process on this machine (spawned, so it imports the
harness afresh), fed trials through its own queue; results come back on one shared queue.

A worker process ends at once on SIGTERM (from the driver, or from its watch once the driver is
gone), its mock server with it; SIGINT is left to the driver (a Ctrl-C at the terminal reaches the
whole process group). Records are written straight into the results directory: it is on this machine.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import queue
import time
from pathlib import Path

from harness.config import Config
from harness.experiment.scheduler import Event, WorkerLost
from harness.experiment.trial import TrialSpec
from harness.processes import CLEANUP_GRACE_S, exit_on_signals, watch_parent

#: Seconds a worker told to end may take to stop its mock server before it is killed.
STOP_GRACE_S = 10.0


def _worker_process(cfg: Config, out: Path, address: str | None, tasks: mp.Queue, results: mp.Queue, wid: int,
                    log_level: int, driver: int) -> None:
    """A worker process: trials from ``tasks`` until None; results (or WorkerOut) to ``results``."""
    from harness.malmo.backends import terminate_all

    exit_on_signals(terminate_all)
    watch_parent(driver)
    logging.basicConfig(level=log_level, format=f"%(asctime)s %(levelname)s worker {wid} %(name)s: %(message)s")
    from harness.experiment.worker import TrialWorker, WorkerOut

    worker = TrialWorker(cfg, out, address)
    try:
        while True:
            spec = tasks.get()
            if spec is None:
                return
            try:
                results.put((wid, worker.run(spec)))
            except WorkerOut as exc:
                results.put((wid, exc))
                return
    finally:
        worker.close()


class LocalExecutor:
    """Worker processes on this machine (see :class:`~.scheduler.Executor`)."""

    def __init__(self, cfg: Config, out: Path):
        self.cfg, self.out = cfg, Path(out)
        self.ctx = mp.get_context("spawn")
        self.results: mp.Queue = self.ctx.Queue()
        self.processes: dict[int, mp.Process] = {}
        self.tasks: dict[int, mp.Queue] = {}

    def start(self, wid: int, address: str | None) -> None:
        self.tasks[wid] = self.ctx.Queue()
        process = self.ctx.Process(target=_worker_process, name=f"clt-worker-{wid}", daemon=True,
                                   args=(self.cfg, self.out, address, self.tasks[wid], self.results, wid,
                                         logging.getLogger().level, os.getpid()))
        process.start()
        self.processes[wid] = process

    def give(self, wid: int, spec: TrialSpec) -> None:
        self.tasks[wid].put(spec)

    def collect(self, timeout: float) -> list[tuple[int, Event]]:
        events: list[tuple[int, Event]] = []
        try:
            events.append(self.results.get(timeout=timeout))
            while True:
                events.append(self.results.get_nowait())
        except queue.Empty:
            pass
        reported = {wid for wid, _ in events}
        events += [(wid, WorkerLost(f"died (exit code {p.exitcode})")) for wid, p in self.processes.items()
                   if not p.is_alive() and wid not in reported]
        return events

    def kill(self, wid: int) -> None:
        process = self.processes.pop(wid)
        self.tasks.pop(wid)
        if process.is_alive():
            process.kill()
            process.join(5)

    def stop(self, wid: int) -> None:
        self._end([wid])

    def shutdown(self, now: bool) -> None:
        if now:
            self._terminate()
        else:
            self._end(list(self.processes))

    def _end(self, wids: list[int]) -> None:
        """Told to end after their trials (all at once), and killed if they have not within the grace."""
        for wid in wids:
            if self.processes[wid].is_alive():
                self.tasks[wid].put(None)
        deadline = time.monotonic() + STOP_GRACE_S
        for wid in wids:
            self.processes[wid].join(max(0.0, deadline - time.monotonic()))
            self.kill(wid)

    def _terminate(self) -> None:
        """Interrupted: SIGTERM to every worker (its trial is dropped, its mock stopped), in parallel,
        and a kill for any still there after the grace."""
        for process in self.processes.values():
            if process.is_alive():
                process.terminate()
        deadline = time.monotonic() + CLEANUP_GRACE_S
        for wid in list(self.processes):
            self.processes[wid].join(max(0.0, deadline - time.monotonic()))
            self.kill(wid)
