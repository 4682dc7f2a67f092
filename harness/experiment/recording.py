"""Which trials are recorded, where their records go, and what happens to a record at the end.

A trial's record is written while it runs under a temporary name (``<key>.jsonl.gz.part`` in the
results directory's ``records/``), so a crash leaves a partial record that says what it is. At the
end :func:`finish_record` closes it and renames it to ``<key>.jsonl.gz``, or, under ``failures``,
deletes it when the trial succeeded. Re-running a trial (a resumed sweep) rewrites its record whole.
A worker without the results directory at hand (a Ray actor) records into a directory of its own
and sends the record back; :func:`keep_record` writes it into the results directory.
:class:`RecordingObserver` writes the trial loop's planning sessions and run entries into the record;
:func:`record_trial` does all of it around one trial.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import quote_plus

from harness.config import Config
from harness.malmo.record import Recorder

if TYPE_CHECKING:
    from harness.agent.plan_run import PlanRunResult
    from harness.malmo.client import MalmoEnvClient
    from harness.experiment.row import RunEntry
    from harness.experiment.trial import TrialObserver
    from harness.planning import Plan, PlanningSession

log = logging.getLogger(__name__)
RECORDS_DIR = "records"
SUFFIX = ".jsonl.gz"
PART = ".part"


def record_mode(cfg: Config) -> str:
    """``experiment.record``, resolved: unset means ``trials`` on the malmo backend, ``none`` on the mock."""
    if cfg.experiment.record is not None:
        return cfg.experiment.record
    return "trials" if cfg.backend.kind == "malmo" else "none"


def record_path(out_dir: Path, key: str) -> Path:
    """Where the finished record of trial ``key`` lives (the key quoted into a file name, reversibly)."""
    return Path(out_dir) / RECORDS_DIR / f"{quote_plus(key, safe='-_.=,@:')}{SUFFIX}"


def open_trial_record(cfg: Config, out_dir: Path, key: str, **meta: Any) -> Recorder | None:
    """A recorder for one trial, or None when ``record_mode(cfg)`` is ``none``. ``meta`` (task, map,
    construal, seed...) goes into the header beside the config's name and backend."""
    if record_mode(cfg) == "none":
        return None
    final = record_path(out_dir, key)
    final.unlink(missing_ok=True)    # a re-run trial's record is rewritten whole, never mixed with an old one
    return Recorder(final.with_name(final.name + PART), trial=key, frames=cfg.experiment.record_frames,
                    meta=header_meta(cfg, **meta))


def header_meta(cfg: Config, **meta: Any) -> dict[str, Any]:
    """What a record's header says of the trial: the config's name and source, the backend (a
    replay on the mock uses its options), and ``meta`` (task, construal, map, seed)."""
    b = cfg.backend
    return {"config": cfg.name, "source": cfg.source,
            "backend": {"kind": b.kind, "ticks_per_step": b.ticks_per_step, "lag_ticks": b.lag_ticks,
                        "mock_clock": b.mock_clock}, **meta}


def finish_record(rec: Recorder | None, success: bool, mode: str, **summary: Any) -> Path | None:
    """Close a trial's record (its ``end`` event holds ``success`` and ``summary``) and keep it under
    its final name, or delete it under ``failures`` when the trial succeeded. Returns the kept path."""
    if rec is None:
        return None
    rec.close(success=success, **summary)
    part = rec.path
    final = part.with_name(part.name[:-len(PART)]) if part.name.endswith(PART) else part
    if mode == "failures" and success:
        part.unlink(missing_ok=True)
        final.unlink(missing_ok=True)    # an older run's record of the same trial
        log.debug("trial succeeded: record %s deleted", part)
        return None
    if final != part:
        part.replace(final)
    return final


def keep_record(out_dir: Path, relative: str, data: bytes) -> Path:
    """A record that came back from a worker elsewhere (a Ray node), written whole under its name
    in ``out_dir`` (through a ``.part`` file, so a crash never leaves a cut record under it)."""
    final = Path(out_dir) / relative
    final.parent.mkdir(parents=True, exist_ok=True)
    part = final.with_name(final.name + PART)
    part.write_bytes(data)
    part.replace(final)
    return final


def _plan(plan: "Plan") -> dict[str, Any]:
    score = None if math.isnan(plan.score) else plan.score
    return {"visits": [[loc, list(items)] for loc, items in plan.visits], "score": score, "level": plan.level,
            "depth": plan.depth}


class RecordingObserver:
    """The trial loop's observer that annotates the record: a ``planning`` note per session (how
    many plans, the top ones with their scores, the ones chosen; ``no_plan`` when there was none)
    and a ``trial_run`` note per run (its row entry). ``then`` is told everything too (``clt trial -v``)."""

    def __init__(self, rec: Recorder, then: "TrialObserver | None" = None, top: int = 5):
        self.rec, self.then, self.top = rec, then, top

    def planned(self, number: int, session: "PlanningSession | None", chosen: Sequence["Plan"]) -> None:
        ranked = session.ranked if session is not None else ()
        self.rec.note("planning", session=number, no_plan=session is None, plans=len(ranked),
                      top=[_plan(p) for p in ranked[:self.top]], chosen=[_plan(p) for p in chosen],
                      depths=list(session.depths) if session is not None else [])
        if self.then is not None:
            self.then.planned(number, session, chosen)

    def ran(self, entry: "RunEntry", result: "PlanRunResult | None") -> None:
        self.rec.note("trial_run", **dataclasses.asdict(entry))
        if self.then is not None:
            self.then.ran(entry, result)


@dataclass
class TrialRecording:
    """What :func:`record_trial` gives the trial: the observer to pass to ``run_trial``, a
    ``success`` to set, and after the block the kept record's ``path`` (None when not kept)."""
    observer: RecordingObserver | None
    success: bool = False
    path: Path | None = None

    def relative_to(self, out_dir: Path) -> str | None:
        """The kept record's path relative to the results directory (what the trial row holds)."""
        return None if self.path is None else str(self.path.relative_to(out_dir))


@contextmanager
def record_trial(cfg: Config, out_dir: Path, client: "MalmoEnvClient", key: str,
                 **meta: Any) -> Iterator[TrialRecording]:
    """Record the trial run inside the block on ``client`` (when ``record_mode(cfg)`` says so):
    the recorder is attached for the block and finished after it, kept or deleted by the mode.
    A trial that raises keeps its record (its ``end`` names the error) and the error goes on."""
    rec = open_trial_record(cfg, out_dir, key, **meta)
    handle = TrialRecording(RecordingObserver(rec) if rec is not None else None)
    client.recorder = rec
    try:
        yield handle
    except BaseException as exc:
        client.recorder = None
        handle.path = finish_record(rec, False, record_mode(cfg), error=f"{type(exc).__name__}: {exc}")
        raise
    client.recorder = None
    handle.path = finish_record(rec, handle.success, record_mode(cfg))
