"""The ``ray`` executor: each worker a Ray actor (one CPU), spread over the cluster's nodes, on
the cluster at ``experiment.ray_address`` or a local Ray instance started for the sweep.

Actors are never restarted by Ray: a dead actor (or one on a node that died) is reported lost, and
the scheduler starts a new one, which Ray places on a node that has room. A trial's record is
written on the actor's node, in a directory of its own, and comes back with the result, so the
driver keeps it in its results directory as the local executor does. Every worker process must
import the harness: on a cluster, install it on every node (as on this machine: ``pip install -e``).
"""

from __future__ import annotations

import os
import time

from harness.config import Config, ConfigError
from harness.experiment.scheduler import Event, WorkerLost
from harness.experiment.trial import TrialSpec
from harness.experiment.worker import TrialResult, TrialWorker, WorkerOut
from harness.processes import handlers_kept

#: Ray's switch between a node reachable from other machines (Linux's default: every server binds
#: all interfaces) and a single-machine node (loopback only); read when ray is imported.
_RAY_CLUSTER_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"
#: Seconds the actors get to stop their mock servers at the end of a sweep.
CLOSE_TIMEOUT_S = 30.0


def import_ray(local: bool):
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


def node_id() -> str:
    """The Ray node this code runs on (what a trial result names as its node)."""
    import ray

    return ray.get_runtime_context().get_node_id()


class RayExecutor:
    """Ray actors, one per worker (see :class:`~.scheduler.Executor`)."""

    def __init__(self, cfg: Config):
        self.cfg = cfg
        self.ray = ray = import_ray(cfg.experiment.ray_address is None)
        self.started_here = not ray.is_initialized()
        if self.started_here:
            with handlers_kept():         # ray.init puts its own in for SIGTERM, which skips our cleanup
                ray.init(address=cfg.experiment.ray_address, include_dashboard=False, log_to_driver=False,
                         ignore_reinit_error=True)
        self.actor_class = ray.remote(num_cpus=1, max_restarts=0, scheduling_strategy="SPREAD")(TrialWorker)
        self.actors: dict = {}            # wid -> actor
        self.running: dict = {}           # object ref -> wid

    def start(self, wid: int, address: str | None) -> None:
        # no results directory: the actor records into one of its own and sends each record back
        self.actors[wid] = self.actor_class.remote(self.cfg, None, address, node_of=node_id)

    def give(self, wid: int, spec: TrialSpec) -> None:
        self.running[self.actors[wid].run.remote(spec)] = wid

    def collect(self, timeout: float) -> list[tuple[int, Event]]:
        if not self.running:              # nothing given out: wait as a collect would
            time.sleep(timeout)
            return []
        ready, _ = self.ray.wait(list(self.running), num_returns=1, timeout=timeout)
        if ready:                         # and whatever else is ready by now
            ready, _ = self.ray.wait(list(self.running), num_returns=len(self.running), timeout=0)
        return [(self.running.pop(ref), self._event(ref)) for ref in ready]

    def _event(self, ref) -> Event:
        exceptions = self.ray.exceptions
        try:
            return self.ray.get(ref)
        except exceptions.RayTaskError as exc:
            if isinstance(exc.cause, WorkerOut):
                return exc.cause
            return TrialResult("error", error=f"{type(exc.cause).__name__}: {exc.cause}")
        except exceptions.RayError as exc:          # the actor died, or its node with it
            return WorkerLost(f"died ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})")

    def kill(self, wid: int) -> None:
        self.running = {ref: w for ref, w in self.running.items() if w != wid}
        self.ray.kill(self.actors.pop(wid), no_restart=True)

    def stop(self, wid: int) -> None:
        self._close([wid])

    def shutdown(self, now: bool) -> None:
        try:
            if now:                       # interrupted: the actors go at once (their mock servers follow them)
                for wid in list(self.actors):
                    self.kill(wid)
            else:
                self._close(list(self.actors))
        finally:
            if self.started_here:
                self.ray.shutdown()

    def _close(self, wids: list[int]) -> None:
        """Each actor stops its mock server (all at once), then goes."""
        closing = [self.actors[wid].close.remote() for wid in wids]
        self.ray.wait(closing, num_returns=len(closing), timeout=CLOSE_TIMEOUT_S)
        for wid in wids:
            self.kill(wid)
