"""Trial records: every mission's game traffic as gzip-compressed JSON lines, one file per trial.

A record is what the agent sent and what the game answered, so that a trial can be looked at
(``clt show``) and re-run without the game that produced it (``clt replay``). One JSON object per
line, each with an ``event``:

- ``header`` (first line): ``format`` (``clt-record``), ``version``, ``trial`` (the trial's key),
  ``harness`` (its version), ``created`` (UTC, wall clock), ``frames`` and free ``meta`` (the
  backend, the condition...);
- ``mission``: a mission started: its XML, the MissionInit token, the service's address and the
  first observation JSON (``first``);
- ``step``: one step of the client: the commands sent (``cmd``), the observation JSON that came
  back (``obs``, null when none arrived), ``reward``, ``done``, ``sent``; ``frame`` (base64) only
  when recording frames;
- ``mission_end``: ``reason`` ``done`` (the game ended it) or ``quit`` (the agent did), ``steps``;
- ``note``: an annotation, ``kind`` and ``data`` (plan runs, planning sessions...);
- ``end`` (last line): the record was closed, with a free summary (``outcome``...).

The writer flushes the compressor after every event other than a step, and after steps at least
once a second, so a crash loses at most the last second of steps; reading such a record
(``partial=True``) keeps every complete line and reports where it ends.

The client calls the recorder it is given (``client.recorder = Recorder(...)``); with none it does
nothing more than test for it.
"""

from __future__ import annotations

import base64
import dataclasses
import gzip
import io
import json
import logging
import time
import zlib
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from clt_world.files import DataError
from harness import __version__

log = logging.getLogger(__name__)
FORMAT = "clt-record"
VERSION = 1
FLUSH_SECONDS = 1.0
EVENTS = {"header", "mission", "step", "mission_end", "note", "end"}
_REQUIRED = {"mission": ("xml", "first"), "step": ("cmd", "obs", "done"), "note": ("kind", "data"),
             "mission_end": ("reason",)}


class RecordError(DataError):
    """A record file is not a clt record, is corrupt, or (unless read partially) incomplete."""


class RecordIncomplete(RecordError):
    """The record stops early: its trial crashed, or the file was cut short."""

    def __init__(self, message: str, complete_lines: int):
        super().__init__(message)
        self.complete_lines = complete_lines


def _dumps(event: dict[str, Any]) -> str:
    return json.dumps(event, separators=(",", ":"), ensure_ascii=False, default=_jsonable)


def _jsonable(value: Any) -> Any:
    """``json.dumps``'s fallback for annotation data: dataclasses, sets and paths."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return dataclasses.asdict(value)
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"a record note cannot hold a {type(value).__name__}: {value!r}")


class Recorder:
    """Writes one trial's record as the trial runs."""

    def __init__(self, path: str | Path, *, trial: str, frames: bool = False, meta: dict[str, Any] | None = None):
        self.path = Path(path)
        self.frames = frames
        self.missions = 0
        self.steps = 0            # in the current mission
        self.lines = 0
        self.closed = False
        self._warned = False
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._gzip = gzip.GzipFile(self.path, "wb", compresslevel=6, mtime=0)
        except OSError as exc:
            raise RecordError(f"{self.path}: cannot write the record: {exc.strerror or exc}") from None
        self._out = io.BufferedWriter(self._gzip, buffer_size=1 << 16)
        self._flushed_at = time.monotonic()
        self._write({"event": "header", "format": FORMAT, "version": VERSION, "trial": trial,
                     "harness": __version__, "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
                     "frames": frames, "meta": meta or {}}, flush=True)

    # -- what the client calls -----------------------------------------------------------------
    # The observation JSON goes in as the text the game sent (with any line breaks, which valid
    # JSON has only as whitespace, made spaces): serialising it again would cost more than all the rest.
    def mission(self, xml: str, token: str, address: str, first: str, frame: bytes = b"") -> None:
        self.missions += 1
        self.steps = 0
        head = {"event": "mission", "n": self.missions, "address": address, "token": token, "xml": xml}
        self._write_line(self._spliced(head, "first", first, self._frame({}, frame)), flush=True)

    def step(self, commands: Sequence[str], info: str, reward: float, done: bool, sent: bool,
             frame: bytes = b"") -> None:
        """One step: the commands and the observation JSON text that came back ("" when none)."""
        self.steps += 1
        tail = self._frame({"reward": reward, "done": done, "sent": sent}, frame)
        self._write_line(self._spliced({"event": "step", "cmd": list(commands)}, "obs", info, tail),
                         flush=time.monotonic() - self._flushed_at >= FLUSH_SECONDS)

    def mission_end(self, reason: str) -> None:
        self._write({"event": "mission_end", "n": self.missions, "reason": reason, "steps": self.steps}, flush=True)

    # -- what the agent and the trial loop call ------------------------------------------------
    def note(self, kind: str, **data: Any) -> None:
        """An annotation: ``kind`` names it, ``data`` is anything JSON can hold (dataclasses too)."""
        self._write({"event": "note", "kind": kind, "data": data}, flush=True)

    def close(self, **summary: Any) -> None:
        """Write the ``end`` event (with ``summary``) and close the file; a second close does nothing."""
        if self.closed:
            return
        try:
            self._write({"event": "end", "lines": self.lines + 1, **summary})
        finally:
            self.closed = True
            self._out.close()

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- writing -------------------------------------------------------------------------------
    def _frame(self, event: dict[str, Any], frame: bytes) -> dict[str, Any]:
        if self.frames and frame:
            event["frame"] = base64.b64encode(frame).decode("ascii")
        return event

    @staticmethod
    def _spliced(head: dict[str, Any], key: str, json_text: str, tail: dict[str, Any]) -> str:
        """``head`` + ``key: <json_text>`` + ``tail`` as one JSON object line, ``json_text`` as it is."""
        value = json_text.replace("\r", " ").replace("\n", " ") if json_text else "null"
        rest = "," + _dumps(tail)[1:] if tail else "}"
        return f'{_dumps(head)[:-1]},"{key}":{value}{rest}'

    def _write(self, event: dict[str, Any], flush: bool = False) -> None:
        self._write_line(_dumps(event), flush)

    def _write_line(self, line: str, flush: bool) -> None:
        if self.closed:   # e.g. a client still attached after the trial finished its record
            if not self._warned:
                log.warning("%s: the record is closed; later events are not recorded", self.path)
                self._warned = True
            return
        self._out.write(line.encode("utf-8") + b"\n")
        self.lines += 1
        if flush:
            self.flush()

    def flush(self) -> None:
        """Push everything written so far through the compressor to the file."""
        self._out.flush()
        self._gzip.flush(zlib.Z_SYNC_FLUSH)
        self._flushed_at = time.monotonic()


# ------------------------------------------------------------------------------------ reading

@dataclass
class Step:
    index: int                       # 1-based within its mission
    line: int
    commands: tuple[str, ...]
    obs: dict[str, Any] | None
    reward: float
    done: bool
    sent: bool


@dataclass
class Mission:
    number: int                      # 1-based within the record
    line: int
    xml: str
    token: str
    address: str
    first: dict[str, Any]
    steps: list[Step] = field(default_factory=list)
    end: dict[str, Any] | None = None
    run: int | None = None           # the plan run it belongs to, when annotated


@dataclass
class Note:
    line: int
    kind: str
    data: dict[str, Any]


@dataclass
class Run:
    """One plan run: its ``plan_run_start`` and ``plan_run_end`` notes and its mission(s).
    A mission recorded outside any annotated plan run is a run of its own, without notes."""
    number: int
    line: int                        # where it begins in the record
    start: dict[str, Any] | None = None
    end: dict[str, Any] | None = None
    missions: list[Mission] = field(default_factory=list)


@dataclass
class Record:
    path: Path
    header: dict[str, Any]
    events: list[Note | Mission] = field(default_factory=list)   # notes and missions in record order
    end: dict[str, Any] | None = None
    problem: str | None = None       # why the record is incomplete (read partially), else None

    @property
    def missions(self) -> list[Mission]:
        return [e for e in self.events if isinstance(e, Mission)]

    @property
    def notes(self) -> list[Note]:
        return [e for e in self.events if isinstance(e, Note)]

    @property
    def trial(self) -> str:
        return str(self.header.get("trial", ""))

    def runs(self) -> list[Run]:
        """Plan runs in order, grouped from the notes around the missions."""
        runs: list[Run] = []
        current: Run | None = None
        for event in self.events:
            if isinstance(event, Note) and event.kind == "plan_run_start":
                current = Run(len(runs) + 1, event.line, start=event.data)
                runs.append(current)
            elif isinstance(event, Note) and event.kind == "plan_run_end" and current is not None:
                current.end = event.data
                current = None
            elif isinstance(event, Mission):
                if current is None:
                    runs.append(Run(len(runs) + 1, event.line, missions=[event]))
                else:
                    current.missions.append(event)
                event.run = (current or runs[-1]).number
        return runs


def _lines(path: Path) -> Iterator[tuple[int, bytes | None, str | None]]:
    """(line number, line, None) for every complete line, then (n, None, why) if the stream stops early."""
    with path.open("rb") as raw:
        if raw.read(2) != b"\x1f\x8b":
            raise RecordError(f"{path}: line 1: not a gzip file (a clt record is gzip-compressed JSON lines)")
        raw.seek(0)
        n = 0
        try:
            with gzip.GzipFile(fileobj=raw, mode="rb") as stream:
                for line in stream:
                    n += 1
                    if not line.endswith(b"\n"):
                        yield n, None, "the record ends in the middle of a line"
                        return
                    yield n, line, None
        except EOFError:
            yield n + 1, None, "the compressed stream ends early (the file was cut short or its writer crashed)"
        except (zlib.error, gzip.BadGzipFile, OSError) as exc:
            raise RecordError(f"{path}: line {n + 1}: corrupt compressed data ({exc})") from None


def read_record(path: str | Path, *, partial: bool = False) -> Record:
    """Read a record. An incomplete one (no ``end``, a cut last line or stream) raises
    :class:`RecordIncomplete` unless ``partial``, which keeps its complete lines and sets ``problem``."""
    path = Path(path)
    try:
        lines = _lines(path)
        record: Record | None = None
        mission: Mission | None = None
        complete = 0
        for n, line, stop in lines:
            if stop is not None:
                return _incomplete(path, record, f"line {n}: {stop}", complete, partial)
            try:
                event = json.loads(line)  # type: ignore[arg-type]
            except (json.JSONDecodeError, UnicodeDecodeError) as exc:
                if n == 1:
                    raise RecordError(f"{path}: line 1: not a clt record (not JSON: {exc})") from None
                raise RecordError(f"{path}: line {n}: corrupt: not JSON ({exc})") from None
            kind = event.get("event") if isinstance(event, dict) else None
            if n == 1:
                record = _header(path, event)
                complete = 1
                continue
            assert record is not None
            if record.end is not None:
                raise RecordError(f"{path}: line {n}: corrupt: a {kind!r} event after the record's end")
            if kind not in EVENTS or kind == "header":
                raise RecordError(f"{path}: line {n}: corrupt: unknown event {kind!r}")
            missing = [k for k in _REQUIRED.get(kind, ()) if k not in event]
            if missing:
                raise RecordError(f"{path}: line {n}: corrupt: a {kind} event without {', '.join(missing)}")
            if kind == "mission":
                mission = Mission(len(record.missions) + 1, n, str(event["xml"]), str(event.get("token", "")),
                                  str(event.get("address", "")), event["first"] or {})
                record.events.append(mission)
            elif kind == "step":
                if mission is None or mission.end is not None:
                    raise RecordError(f"{path}: line {n}: corrupt: a step outside a mission")
                if not isinstance(event["cmd"], list) or not isinstance(event["obs"], (dict, type(None))):
                    raise RecordError(f"{path}: line {n}: corrupt: a step's cmd must be a list, obs an object")
                mission.steps.append(Step(len(mission.steps) + 1, n, tuple(map(str, event["cmd"])), event["obs"],
                                          float(event.get("reward", 0.0)), bool(event["done"]),
                                          bool(event.get("sent", True))))
            elif kind == "mission_end":
                if mission is None:
                    raise RecordError(f"{path}: line {n}: corrupt: a mission end before any mission")
                mission.end = event
            elif kind == "note":
                if not isinstance(event["data"], dict):
                    raise RecordError(f"{path}: line {n}: corrupt: a note's data must be an object")
                record.events.append(Note(n, str(event["kind"]), event["data"]))
            else:
                record.end = event
            complete = n
    except OSError as exc:
        raise RecordError(f"{path}: cannot read the record: {exc.strerror or exc}") from None
    if record is None:
        raise RecordError(f"{path}: line 1: not a clt record (the file is empty)")
    if record.end is None:
        return _incomplete(path, record, f"line {complete + 1}: the record has no end event "
                                         "(its trial was interrupted)", complete, partial)
    return record


def _header(path: Path, event: Any) -> Record:
    if not isinstance(event, dict) or event.get("event") != "header" or event.get("format") != FORMAT:
        raise RecordError(f"{path}: line 1: not a clt record (the first line is not a {FORMAT} header)")
    version = event.get("version")
    if not isinstance(version, int) or version > VERSION:
        raise RecordError(f"{path}: line 1: record format version {version!r}; this harness reads "
                          f"versions up to {VERSION}")
    return Record(path, event)


def _incomplete(path: Path, record: Record | None, where: str, complete: int, partial: bool) -> Record:
    if record is None:
        raise RecordError(f"{path}: {where}, before its header")
    message = f"{path}: {where}; the first {complete} lines are complete"
    if not partial:
        raise RecordIncomplete(message, complete)
    record.problem = message
    return record
