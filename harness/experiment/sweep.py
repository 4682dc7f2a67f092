"""The sweep: every trial of a config's grid, run by parallel workers, stored as it ends.

The grid (tasks x maps x construals x seeds) comes from the config. Trials already in the
results store under the config's hash are skipped, so the same command after a crash or
``kill -9`` runs only what is missing and never runs a finished trial twice. Each worker has its
own backend (:mod:`.worker`); only this driver writes the store.

One scheduler (:mod:`.scheduler`) decides for both executors: a trial that raises is retried
``experiment.retries`` times, then stored as an error (and run again by the next sweep); a worker
that dies or overruns ``experiment.trial_timeout_s`` is replaced and its trial retried. Executors:
- ``local`` (:mod:`.local_executor`): worker processes on this machine.
- ``ray`` (:mod:`.ray_executor`): Ray actors, on a cluster with ``experiment.ray_address``, each
  running its own mock server or Malmo client; results, with each trial's record, come back to this
  driver, which keeps the records in ``out/records/`` and the rows in the same store.

Stopping: when the sweep is interrupted (a stop signal in the driver, see :mod:`harness.processes`)
its workers are stopped at once (each stops its mock server first), the store is closed with every
finished trial in it, and the interruption goes on to the caller. Each worker process also watches
the driver and stops by itself when the driver is gone.
"""

from __future__ import annotations

import logging
import os
import time
from collections import Counter
from collections.abc import Callable, Iterator
from contextlib import closing
from dataclasses import dataclass, field
from pathlib import Path

from harness.config import Config, ConfigError, check_tasks, config_hash, resolved_settings
from harness.experiment.recording import keep_record
from harness.experiment.scheduler import schedule
from harness.experiment.store import ResultStore, trial_key
from harness.experiment.trial import TrialSpec
from clt_world import load_world
from harness.experiment.worker import TrialResult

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
    #: Trials run per node, where the executor names nodes (Ray: its node ids).
    nodes: Counter = field(default_factory=Counter)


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


def _store(store: ResultStore, cfg: Config, digest: str, spec: TrialSpec, attempts: int, result: TrialResult,
           summary: SweepSummary) -> None:
    """The trial's record (when it came back as bytes) into the results directory, then its row."""
    if result.record_data is not None:
        keep_record(store.directory, result.record, result.record_data)
    if result.node is not None:
        summary.nodes[result.node] += 1
    if result.status == "done":
        store.put_row(result.row, attempts)
        summary.done += 1
        summary.succeeded += result.row["result"] == "success"
    else:
        store.put_error(digest, cfg.name, spec.task, spec.construal, spec.map, spec.seed, attempts, result.error)
        summary.errors += 1


# --------------------------------------------------------------------------- executors

def _run_local(cfg: Config, out: Path, todo: list[TrialSpec], addresses: list[str | None]) -> Iterator:
    from harness.experiment.local_executor import LocalExecutor

    yield from schedule(LocalExecutor(cfg, out), cfg, todo, addresses)


def _run_ray(cfg: Config, out: Path, todo: list[TrialSpec], addresses: list[str | None]) -> Iterator:
    from harness.experiment.ray_executor import RayExecutor

    yield from schedule(RayExecutor(cfg), cfg, todo, addresses)
