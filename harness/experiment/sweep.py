"""The sweep: every trial of a config's grid, run by parallel workers, stored as it ends.

The grid (tasks x maps x construals x seeds) comes from the config. Trials already in the
results store under the config's hash are skipped, so the same command after a crash or
``kill -9`` runs only what is missing and never runs a finished trial twice. Each worker has its
own backend (:mod:`.worker`); only this driver writes the store.

Executors:
- ``local``: worker processes on this machine. A worker that dies or overruns
  ``experiment.trial_timeout_s`` is replaced and its trial retried.
- ``ray``: Ray actors (on a cluster with ``experiment.ray_address``), each running its own mock
  servers or Malmo client; results come back to this driver and into the same store.

A trial that raises is retried ``experiment.retries`` times, then stored as an error (and run
again by the next sweep).

Stopping: when the sweep is interrupted (a stop signal in the driver, see :mod:`harness.processes`)
its workers are stopped at once (each stops its mock server first), the store is closed with every
finished trial in it, and the interruption goes on to the caller. Each worker process also watches
the driver and stops by itself when the driver is gone.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import queue
import time
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import closing
from dataclasses import dataclass, field
from pathlib import Path

from harness.config import Config, ConfigError, check_tasks, config_hash, resolved_settings
from harness.experiment.store import ResultStore, trial_key
from harness.experiment.trial import TrialSpec
from harness.malmo.client import MalmoUnavailable
from harness.processes import CLEANUP_GRACE_S, exit_on_signals, handlers_kept, watch_parent
from clt_world import load_world

log = logging.getLogger(__name__)


def grid(cfg: Config) -> list[TrialSpec]:
    """Every trial of the grid, map by map (a worker builds each map's knowledge once) and seed
    by seed: the trials of one map and seed share one world (its items), whose mission template
    and, on the mock, whose drawing are built once and kept for the next trials while they last."""
    g = cfg.grid
    return [TrialSpec(task, construal, map_name, seed)
            for map_name in g.maps for seed in g.seeds for task in g.tasks for construal in g.construals]


@dataclass
class SweepSummary:
    total: int
    skipped: int                 # already in the store
    done: int = 0
    succeeded: int = 0
    errors: int = 0
    wall_s: float = 0.0
    workers: int = 0             # started: at most one per trial to run
    workers_out: list[str] = field(default_factory=list)


@dataclass
class _Pending:
    spec: TrialSpec
    attempt: int = 1


def addresses_for(cfg: Config, workers: int) -> list[str | None]:
    """Per worker: its Malmo client (malmo backend), or None (the worker starts a mock)."""
    if cfg.backend.kind == "mock":
        return [None] * workers
    listed = len(cfg.backend.malmo)
    if workers > listed:
        raise ConfigError(f"workers: {workers} workers need {workers} Malmo clients, but backend.malmo lists "
                          f"{listed} in {cfg.source} (give --workers {listed} or list more clients)")
    return list(cfg.backend.malmo[:workers])


def run_sweep(cfg: Config, out: Path, *, workers: int | None = None, executor: str | None = None,
              progress: Callable[[SweepSummary], None] | None = None,
              on_start: Callable[[SweepSummary], None] | None = None) -> SweepSummary:
    """Run every trial of ``cfg``'s grid not yet in ``out``'s store; ``on_start`` hears how many
    (and how many workers start) once everything is checked, ``progress`` after every trial."""
    world = load_world(cfg.clt_dir, cfg.data.verify_checksums)
    check_tasks(cfg, list(world.items))
    workers = workers or cfg.experiment.workers
    executor = executor or cfg.experiment.executor
    addresses = addresses_for(cfg, workers)
    digest = config_hash(cfg)
    t0 = time.perf_counter()
    with ResultStore(out) as store:
        store.put_condition(digest, cfg.name, resolved_settings(cfg))
        done = store.done_keys(digest)
        trials = grid(cfg)
        todo = [s for s in trials if trial_key(digest, s.task, s.construal, s.map, s.seed) not in done]
        addresses = addresses[:len(todo)]          # a worker without a trial would only cost its start-up
        summary = SweepSummary(total=len(trials), skipped=len(trials) - len(todo), workers=len(addresses))
        log.debug("sweep %s: %d trials, %d already stored, %d to run on %d %s worker(s)", cfg.name,
                  summary.total, summary.skipped, len(todo), summary.workers, executor)
        _warn_if_crowded(cfg, executor, summary.workers)
        if on_start is not None:
            on_start(summary)
        if todo:
            run = _run_local if executor == "local" else _run_ray
            with closing(run(cfg, Path(out), todo, addresses)) as results:
                for spec, attempts, result in results:
                    _store(store, cfg, digest, spec, attempts, result, summary)
                    if progress is not None:
                        progress(summary)
    summary.wall_s = time.perf_counter() - t0
    return summary


def _warn_if_crowded(cfg: Config, executor: str, workers: int) -> None:
    """More local workers than CPUs, each with its mock server, share the CPUs: no faster in all."""
    cpus = os.cpu_count() or 1
    if executor == "local" and cfg.backend.kind == "mock" and workers > cpus:
        log.warning("%d workers on %d CPUs: each worker and its mock server share them, so the sweep is no "
                    "faster than with %d (and needs more memory); give --workers %d", workers, cpus, cpus, cpus)


def _store(store: ResultStore, cfg: Config, digest: str, spec: TrialSpec, attempts: int, result,
           summary: SweepSummary) -> None:
    if result.status == "done":
        store.put_row(result.row, attempts)
        summary.done += 1
        summary.succeeded += result.row["result"] == "success"
    else:
        store.put_error(digest, cfg.name, spec.task, spec.construal, spec.map, spec.seed, attempts, result.error)
        summary.errors += 1


# --------------------------------------------------------------------------- local processes

def _worker_process(cfg: Config, out: Path, address: str | None, tasks: mp.Queue, results: mp.Queue, wid: int,
                    log_level: int, driver: int) -> None:
    """A worker process: trials from ``tasks`` until None; results to ``results``. SIGTERM (from the
    driver, or from the watch once the driver is gone) ends it at once, its mock server with it;
    SIGINT is left to the driver (a Ctrl-C at the terminal reaches the whole process group)."""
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


class _LocalWorker:
    def __init__(self, ctx, cfg: Config, out: Path, address: str | None, results: mp.Queue, wid: int):
        self.address, self.wid = address, wid
        self.tasks: mp.Queue = ctx.Queue()
        self.process = ctx.Process(target=_worker_process, name=f"clt-worker-{wid}",
                                   args=(cfg, out, address, self.tasks, results, wid, logging.getLogger().level,
                                         os.getpid()),
                                   daemon=True)
        self.process.start()
        self.current: _Pending | None = None
        self.since = 0.0

    def give(self, item: _Pending) -> None:
        self.current, self.since = item, time.monotonic()
        self.tasks.put(item.spec)

    def stop(self) -> None:
        """After its trial: the worker is told to end, and killed if it has not within 10 s."""
        if self.process.is_alive():
            self.tasks.put(None)
            self.process.join(10)
        self.kill()

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
            self.process.join(5)


def _stop_now(workers: list[_LocalWorker]) -> None:
    """Interrupted: every worker stops at once (SIGTERM: its trial is dropped, its mock stopped),
    all in parallel, and is killed if it has not within the grace."""
    for w in workers:
        if w.process.is_alive():
            w.process.terminate()
    deadline = time.monotonic() + CLEANUP_GRACE_S
    for w in workers:
        w.process.join(max(0.0, deadline - time.monotonic()))
        w.kill()


def _run_local(cfg: Config, out: Path, todo: list[TrialSpec], addresses: list[str | None]) -> Iterator:
    from harness.experiment.worker import TrialResult

    ctx = mp.get_context("spawn")
    results: mp.Queue = ctx.Queue()
    pending = deque(_Pending(s) for s in todo)
    workers = {wid: _LocalWorker(ctx, cfg, out, a, results, wid) for wid, a in enumerate(addresses)}
    next_id = len(workers)
    timeout = cfg.experiment.trial_timeout_s

    def retry_or_give_up(item: _Pending, result: TrialResult):
        if item.attempt <= cfg.experiment.retries:
            pending.appendleft(_Pending(item.spec, item.attempt + 1))
            return None
        return (item.spec, item.attempt, result)

    try:
        while pending or any(w.current for w in workers.values()):
            if not workers:
                raise MalmoUnavailable("every worker was taken out (no backend answers; see the log lines above); "
                                       "the finished trials are stored: run the same command again to resume")
            for w in workers.values():
                if w.current is None and pending:
                    w.give(pending.popleft())
            try:
                wid, result = results.get(timeout=0.5)
            except queue.Empty:
                wid, result = None, None
            if wid is not None and wid in workers:
                w = workers[wid]
                item, w.current = w.current, None
                if isinstance(result, Exception):      # WorkerOut: this backend is gone
                    log.warning("worker %d taken out: %s", wid, result)
                    w.stop()
                    del workers[wid]
                    if item is not None:
                        pending.appendleft(item)
                    continue
                if item is None:
                    continue
                if result.status == "done":
                    yield (item.spec, item.attempt, result)
                else:
                    given_up = retry_or_give_up(item, result)
                    if given_up:
                        yield given_up
            for wid, w in list(workers.items()):          # dead or overrunning workers are replaced
                overran = w.current is not None and time.monotonic() - w.since > timeout
                if w.process.is_alive() and not overran:
                    continue
                why = (f"worker {wid} overran experiment.trial_timeout_s ({timeout:g} s)" if overran
                       else f"worker {wid} died (exit code {w.process.exitcode})")
                log.error("%s; starting a new worker", why)
                item = w.current
                w.current = None
                w.stop()
                del workers[wid]
                workers[next_id] = _LocalWorker(ctx, cfg, out, w.address, results, next_id)
                next_id += 1
                if item is not None:
                    given_up = retry_or_give_up(item, TrialResult("error", error=why, backend_failed=True))
                    if given_up:
                        yield given_up
    except BaseException:            # interrupted (or closed early): nothing more is wanted from them
        _stop_now(list(workers.values()))
        raise
    finally:
        for w in workers.values():
            w.stop()


# --------------------------------------------------------------------------- ray

#: Ray's switch between a node reachable from other machines (Linux's default: every server binds
#: all interfaces) and a single-machine node (loopback only); read when ray is imported.
_RAY_CLUSTER_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"


def _import_ray(local: bool):
    """``ray``; for a local instance (no ``experiment.ray_address``), one whose servers listen on
    127.0.0.1 only, as they would be unauthenticated to the whole network otherwise."""
    if local:
        os.environ[_RAY_CLUSTER_ENV] = "0"
    try:
        import ray
        from ray._private import ray_constants
    except ImportError:
        raise ConfigError("experiment.executor: ray needs the ray extra: pip install 'clt-harness[ray]'") from None
    if local:
        ray_constants.ENABLE_RAY_CLUSTER = False     # ray imported before: the same switch, already read
    return ray


def _run_ray(cfg: Config, out: Path, todo: list[TrialSpec], addresses: list[str | None]) -> Iterator:
    local = cfg.experiment.ray_address is None
    ray = _import_ray(local)
    from harness.experiment.worker import TrialResult, TrialWorker, WorkerOut

    started_here = not ray.is_initialized()
    if started_here:
        with handlers_kept():         # ray.init puts its own in for SIGTERM, which skips our cleanup
            ray.init(address=cfg.experiment.ray_address, include_dashboard=False, log_to_driver=False,
                     ignore_reinit_error=True)
    Actor = ray.remote(num_cpus=1, max_restarts=3)(TrialWorker)
    actors = {wid: Actor.remote(cfg, out, a) for wid, a in enumerate(addresses)}
    pending = deque(_Pending(s) for s in todo)
    running: dict = {}       # object ref -> (wid, item)
    try:
        while pending or running:
            if not actors and not running:
                raise MalmoUnavailable("every Ray worker was taken out (no backend answers); the finished trials "
                                       "are stored: run the same command again to resume")
            busy = {wid for wid, _ in running.values()}
            for wid, actor in actors.items():
                if wid not in busy and pending:
                    item = pending.popleft()
                    running[actor.run.remote(item.spec)] = (wid, item)
            ready, _ = ray.wait(list(running), num_returns=1, timeout=cfg.experiment.trial_timeout_s)
            if not ready:
                raise RuntimeError(f"no Ray trial finished within experiment.trial_timeout_s "
                                   f"({cfg.experiment.trial_timeout_s:g} s)")
            ref = ready[0]
            wid, item = running.pop(ref)
            try:
                result = ray.get(ref)
            except ray.exceptions.RayTaskError as exc:
                if isinstance(exc.cause, WorkerOut):
                    log.warning("Ray worker %d taken out: %s", wid, exc.cause)
                    actors.pop(wid, None)
                    pending.appendleft(item)
                    continue
                result = TrialResult("error", error=f"{type(exc.cause).__name__}: {exc.cause}")
            except ray.exceptions.RayActorError as exc:
                result = TrialResult("error", error=f"Ray worker {wid} died: {exc}", backend_failed=True)
            if result.status == "done" or item.attempt > cfg.experiment.retries:
                yield (item.spec, item.attempt, result)
            else:
                pending.appendleft(_Pending(item.spec, item.attempt + 1))
    except BaseException:            # interrupted: the actors go at once (their mock servers follow them)
        for actor in actors.values():
            ray.kill(actor)
        actors.clear()
        raise
    finally:
        for actor in actors.values():
            try:
                ray.get(actor.close.remote(), timeout=30)
            except Exception:  # noqa: BLE001 - a dead actor cannot close
                pass
        if started_here:
            ray.shutdown()
