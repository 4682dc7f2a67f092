"""A sweep worker: one backend (a mock server it starts, or one Malmo client), one MalmoEnv
connection, and the per-map contexts, kept across the trials it is given.

The same worker runs inside a local worker process and inside a Ray actor. Given no results
directory (a Ray actor, maybe on another machine), it records each trial into a directory of its
own and sends the record back with the result, for the driver to keep. A trial that raises
is reported as an error; if the backend itself failed (connection lost, time-out, a mission that
would not start) the worker restarts its mock server, or reconnects to its Malmo client, before
the next trial. A Malmo client that cannot be reached again takes the worker out.
"""

from __future__ import annotations

import dataclasses
import logging
import shutil
import tempfile
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from harness.agent.session import client_for
from harness.config import Config, config_hash
from harness.experiment.recording import TrialRecording, record_trial
from harness.experiment.store import trial_key
from harness.experiment.trial import MapContext, TrialSpec, run_trial
from harness.malmo.backends import Address, MockServer, mock_args, parse_address
from harness.malmo.client import MalmoEnvClient, MalmoUnavailable, MissionError
from harness.malmo.protocol import ProtocolError
from clt_world import load_world

log = logging.getLogger(__name__)

#: Errors that mean the game, not the trial, failed.
BACKEND_ERRORS = (MalmoUnavailable, MissionError, ProtocolError, ConnectionError, TimeoutError)


class WorkerOut(RuntimeError):
    """The worker's backend is gone for good (a Malmo client that cannot be reached)."""


@dataclass(frozen=True)
class TrialResult:
    status: str                 # done | error
    row: dict | None = None
    error: str | None = None
    backend_failed: bool = False
    #: The trial's kept record, relative to the results directory (done or not), and its bytes
    #: when the worker recorded it elsewhere (for the driver to write there).
    record: str | None = None
    record_data: bytes | None = None
    #: Where it ran, as the executor names its nodes (None: this machine).
    node: str | None = None


class TrialWorker:
    """``out``: the results directory its records go to; None: a directory of its own, each
    record sent back with its result. ``node_of`` names where it runs, for its results."""

    def __init__(self, cfg: Config, out: Path | None, malmo_address: str | None = None, *,
                 node_of: Callable[[], str] | None = None):
        self.cfg = cfg
        self.ships_records = out is None
        self.out = Path(tempfile.mkdtemp(prefix="clt-records-")) if out is None else Path(out)
        self.node = node_of() if node_of is not None else None
        self.digest = config_hash(cfg)
        self.world = load_world(cfg.clt_dir, cfg.data.verify_checksums)
        self.malmo = parse_address(malmo_address) if malmo_address else None
        self.server: MockServer | None = None
        self.client: MalmoEnvClient | None = None
        self.contexts: dict[str, MapContext] = {}

    # -- the backend -------------------------------------------------------------------------
    def _address(self) -> Address:
        if self.malmo is not None:
            return self.malmo
        if self.server is None or self.server.process.poll() is not None:
            b = self.cfg.backend
            self.server = MockServer(b.ticks_per_step, b.lag_ticks, extra_args=mock_args(b))
        return self.server.address

    def _client(self) -> MalmoEnvClient:
        if self.client is None:
            self.client = client_for(self._address(), self.cfg)
            self.client.connect()
        return self.client

    def reset_backend(self, why: str = "after a failure") -> None:
        """Drop the connection and, for a mock, the server; the next trial starts afresh."""
        if self.client is not None:
            try:
                self.client.close()
            except Exception:  # noqa: BLE001 - a dead peer may fail in any way while closing
                log.debug("closing a failed client", exc_info=True)
            self.client = None
        if self.server is not None:
            self.server.stop()
            self.server = None
            if why:
                log.warning("mock server stopped %s; the next trial starts a new one", why)

    def close(self) -> None:
        self.reset_backend(why="")
        if self.ships_records:
            shutil.rmtree(self.out, ignore_errors=True)

    # -- trials ------------------------------------------------------------------------------
    def context(self, map_name: str) -> MapContext:
        if map_name not in self.contexts:
            self.contexts[map_name] = MapContext.build(self.cfg, self.world, map_name)
        return self.contexts[map_name]

    def run(self, spec: TrialSpec) -> TrialResult:
        """The trial's result, with its kept record (and its bytes, when shipped) and this worker's node."""
        kept: list[TrialRecording] = []
        result = self._run(spec, kept)
        path = kept[0].path if kept else None
        record = kept[0].relative_to(self.out) if kept else None
        data = None
        if self.ships_records and path is not None:
            data = path.read_bytes()
            path.unlink()
        return dataclasses.replace(result, record=record, record_data=data, node=self.node)

    def _run(self, spec: TrialSpec, kept: list[TrialRecording]) -> TrialResult:
        """The trial run; ``kept`` gets its recording (whose ``path`` is set once it has ended)."""
        try:
            client = self._client()
        except MalmoUnavailable as exc:
            if self.malmo is not None:
                raise WorkerOut(str(exc)) from None
            self.reset_backend()
            return TrialResult("error", error=f"backend: {exc}", backend_failed=True)
        key = trial_key(self.digest, spec.task, spec.construal, spec.map, spec.seed)
        try:
            with record_trial(self.cfg, self.out, client, key, task=spec.task, construal=spec.construal,
                              map=spec.map, seed=spec.seed) as recording:
                kept.append(recording)
                outcome = run_trial(self.context(spec.map), spec, client, observer=recording.observer)
                recording.success = outcome.row.result == "success"
        except BACKEND_ERRORS as exc:
            log.warning("trial %s/%s/%s/%d: the backend failed: %s", spec.task, spec.construal, spec.map,
                        spec.seed, exc)
            self.reset_backend()
            return TrialResult("error", error=f"{type(exc).__name__}: {exc}", backend_failed=True)
        except Exception as exc:  # noqa: BLE001 - any failure of one trial is stored and retried
            log.warning("trial %s/%s/%s/%d raised %s", spec.task, spec.construal, spec.map, spec.seed,
                        traceback.format_exc())
            self.reset_backend()
            return TrialResult("error", error=f"{type(exc).__name__}: {exc}")
        row = dataclasses.replace(outcome.row, record=recording.relative_to(self.out))
        return TrialResult("done", row=row.to_dict())
