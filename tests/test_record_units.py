"""Records written and read without a game: every event kept in order, runs grouped from their
notes, and each kind of damage named by file and line (read whole, or partially)."""

from __future__ import annotations

import gzip
import json

import pytest

from harness.malmo.record import Recorder, RecordError, RecordIncomplete, read_record


def write(path, *lines) -> None:
    with gzip.open(path, "wt", encoding="utf-8") as f:
        for line in lines:
            f.write((line if isinstance(line, str) else json.dumps(line)) + "\n")


HEADER = {"event": "header", "format": "clt-record", "version": 1, "trial": "t", "frames": False}
MISSION = {"event": "mission", "n": 1, "xml": "<Mission/>", "token": "tok", "address": "127.0.0.1:1",
           "first": {"XPos": 0.5}}
STEP = {"event": "step", "cmd": ["move 1"], "obs": {"XPos": 1.5}, "reward": 0.5, "done": False, "sent": True}
END = {"event": "end", "lines": 9}


def two_runs(path) -> None:
    with Recorder(path, trial="a/b", frames=True, meta={"backend": "mock"}) as rec:
        rec.note("setup", n=1)
        rec.note("plan_run_start", visits=["house"])
        rec.mission("<Mission/>", "tok", "127.0.0.1:1", '{"XPos": 0.5,\n "ZPos": 1}', frame=b"\x01\x02")
        rec.step(["move 1"], '{"XPos": 1.5}', 0.25, False, True, frame=b"\x03")
        rec.step(["move 0"], "", 0.0, True, False)
        rec.mission_end("done")
        rec.note("plan_run_end", success=True, steps=2)
        rec.mission("<Mission2/>", "tok2", "127.0.0.1:2", '{"XPos": 9}')
        rec.mission_end("quit")


def test_a_record_keeps_every_event_in_order_and_groups_the_runs(tmp_path):
    path = tmp_path / "r.jsonl.gz"
    two_runs(path)
    record = read_record(path)
    assert record.trial == "a/b" and record.header["frames"] is True and record.header["meta"] == {"backend": "mock"}
    assert record.problem is None and record.end["lines"] == 11
    assert [n.kind for n in record.notes] == ["setup", "plan_run_start", "plan_run_end"]
    first, second = record.missions
    assert (first.number, first.xml, first.token, first.address) == (1, "<Mission/>", "tok", "127.0.0.1:1")
    assert first.first == {"XPos": 0.5, "ZPos": 1} and first.end["reason"] == "done" and first.end["steps"] == 2
    one, two = first.steps
    assert (one.index, one.commands, one.obs, one.reward, one.done, one.sent) == (1, ("move 1",), {"XPos": 1.5},
                                                                                   0.25, False, True)
    assert (two.index, two.obs, two.done, two.sent) == (2, None, True, False)
    assert one.line == first.line + 1 and two.line == first.line + 2
    assert second.number == 2 and second.end["reason"] == "quit" and second.steps == []
    runs = record.runs()
    assert [(r.number, len(r.missions)) for r in runs] == [(1, 1), (2, 1)]
    assert runs[0].start == {"visits": ["house"]} and runs[0].end == {"success": True, "steps": 2}
    assert runs[1].start is None and runs[1].end is None          # a mission outside any annotated run
    assert (first.run, second.run) == (1, 2)
    with gzip.open(path, "rt", encoding="utf-8") as f:
        lines = [json.loads(line) for line in f]
    assert lines[3]["frame"] == "AQI=" and lines[4]["frame"] == "Aw==" and "frame" not in lines[5]


def test_frames_are_left_out_unless_asked_for(tmp_path):
    path = tmp_path / "r.jsonl.gz"
    with Recorder(path, trial="t") as rec:
        rec.mission("<Mission/>", "tok", "a:1", "{}", frame=b"\x01")
        rec.step([], "{}", 0.0, False, True, frame=b"\x01")
    with gzip.open(path, "rt", encoding="utf-8") as f:
        assert not any("frame" in json.loads(line) for line in f)


@pytest.mark.parametrize("lines, message", [
    ([HEADER, MISSION, "{not json"], r"line 3: corrupt: not JSON"),
    ([HEADER, {"event": "party"}], r"line 2: corrupt: unknown event 'party'"),
    ([HEADER, HEADER], r"line 2: corrupt: unknown event 'header'"),
    ([HEADER, {"event": "mission", "xml": "<M/>"}], r"line 2: corrupt: a mission event without first"),
    ([HEADER, MISSION, {"event": "step", "cmd": []}], r"line 3: corrupt: a step event without obs, done"),
    ([HEADER, STEP], r"line 2: corrupt: a step outside a mission"),
    ([HEADER, MISSION, {"event": "mission_end", "reason": "quit"}, STEP], r"line 4: corrupt: a step outside a mission"),
    ([HEADER, MISSION, {**STEP, "cmd": "move 1"}], r"line 3: corrupt: a step's cmd must be a list, obs an object"),
    ([HEADER, MISSION, {**STEP, "obs": [1]}], r"line 3: corrupt: a step's cmd must be a list, obs an object"),
    ([HEADER, {"event": "mission_end", "reason": "quit"}], r"line 2: corrupt: a mission end before any mission"),
    ([HEADER, {"event": "note", "kind": "k", "data": [1]}], r"line 2: corrupt: a note's data must be an object"),
    ([HEADER, END, {"event": "note", "kind": "k", "data": {}}], r"line 3: corrupt: a 'note' event after the record"),
    (["[1, 2]"], r"line 1: not a clt record \(the first line is not a clt-record header\)"),
    (["{bad"], r"line 1: not a clt record \(not JSON"),
    ([{**HEADER, "format": "other"}], r"line 1: not a clt record"),
    ([{**HEADER, "version": 2}], r"line 1: record format version 2; this harness reads versions up to 1"),
    ([{**HEADER, "version": "1"}], r"line 1: record format version '1'"),
])
def test_damage_is_named_by_file_and_line(tmp_path, lines, message):
    path = tmp_path / "bad.jsonl.gz"
    write(path, *lines)
    with pytest.raises(RecordError, match=rf"^{path}: {message}"):
        read_record(path)
    with pytest.raises(RecordError, match=rf"^{path}: {message}"):
        read_record(path, partial=True)          # corrupt is corrupt, read partially or not


def test_an_empty_file_and_a_file_that_is_not_gzip(tmp_path):
    empty = tmp_path / "empty.jsonl.gz"
    write(empty)
    with pytest.raises(RecordError, match=rf"^{empty}: line 1: not a clt record \(the file is empty\)"):
        read_record(empty)
    plain = tmp_path / "plain.jsonl.gz"
    plain.write_text("{}\n")
    with pytest.raises(RecordError, match=rf"^{plain}: line 1: not a gzip file"):
        read_record(plain)
    with pytest.raises(RecordError, match=rf"^{tmp_path / 'none.gz'}: cannot read the record"):
        read_record(tmp_path / "none.gz")


def test_a_record_without_its_end_is_incomplete_unless_read_partially(tmp_path):
    path = tmp_path / "open.jsonl.gz"
    write(path, HEADER, MISSION, STEP, STEP)
    with pytest.raises(RecordIncomplete) as err:
        read_record(path)
    assert err.value.complete_lines == 4
    assert str(err.value) == (f"{path}: line 5: the record has no end event (its trial was interrupted); "
                              "the first 4 lines are complete")
    record = read_record(path, partial=True)
    assert record.problem == str(err.value) and len(record.missions[0].steps) == 2


def test_a_record_cut_mid_line_keeps_its_complete_lines(tmp_path):
    path = tmp_path / "cut.jsonl.gz"
    with gzip.open(path, "wt", encoding="utf-8") as f:
        f.write("\n".join(json.dumps(e) for e in (HEADER, MISSION, STEP)) + '\n{"event": "st')
    with pytest.raises(RecordIncomplete) as err:
        read_record(path)
    assert err.value.complete_lines == 3 and "line 4: the record ends in the middle of a line" in str(err.value)
    record = read_record(path, partial=True)
    assert len(record.missions[0].steps) == 1 and "the first 3 lines are complete" in record.problem
    header_only = tmp_path / "header_cut.jsonl.gz"
    with gzip.open(header_only, "wt", encoding="utf-8") as f:
        f.write('{"event": "hea')
    with pytest.raises(RecordError, match=r"line 1: the record ends in the middle of a line, before its header"):
        read_record(header_only, partial=True)


def test_a_record_that_cannot_be_written_is_one_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(RecordError, match=rf"^{blocker / 'r.jsonl.gz'}: cannot write the record"):
        Recorder(blocker / "r.jsonl.gz", trial="t")


def test_notes_hold_dataclasses_sets_and_paths_and_refuse_the_rest(tmp_path):
    import dataclasses
    from pathlib import Path

    @dataclasses.dataclass
    class Visit:
        location: str

    path = tmp_path / "n.jsonl.gz"
    with Recorder(path, trial="t") as rec:
        rec.note("k", visit=Visit("house"), seen={"b", "a"}, where=Path("/x/y"))
        with pytest.raises(TypeError, match="a record note cannot hold a object"):
            rec.note("bad", thing=object())
    (note,) = [n for n in read_record(path, partial=True).notes if n.kind == "k"]
    assert note.data == {"visit": {"location": "house"}, "seen": ["a", "b"], "where": "/x/y"}


def test_every_event_but_a_step_reaches_the_file_at_once(tmp_path, monkeypatch):
    from harness import __version__
    from harness.malmo import record as record_module

    class Clock:                 # never moves: steps alone would wait for the next flush
        @staticmethod
        def monotonic() -> float:
            return 5.0

    monkeypatch.setattr(record_module, "time", Clock)
    path = tmp_path / "r.jsonl.gz"
    rec = Recorder(path, trial="t")
    assert read_record(path, partial=True).header["harness"] == __version__
    rec.note("first", n=1)
    assert [n.kind for n in read_record(path, partial=True).notes] == ["first"]
    rec.mission("<Mission/>", "tok", "a:1", "{}")
    assert len(read_record(path, partial=True).missions) == 1
    rec.step(["move 1"], "{}", 0.0, False, True)
    rec.mission_end("quit")
    (m,) = read_record(path, partial=True).missions
    assert m.end is not None and len(m.steps) == 1        # the end pushed the step out with it
    rec.close()


def test_lines_are_compact_utf8_json_numbered_per_mission(tmp_path):
    path = tmp_path / "r.jsonl.gz"
    with Recorder(path, trial="t") as rec:
        rec.note("café", where="Zürich")
        for _ in range(2):
            rec.mission("<Mission/>", "tok", "a:1", "{}")
            rec.step([], "{}", 0.0, False, True)
            rec.mission_end("done")
    raw = gzip.decompress(path.read_bytes()).decode("utf-8").splitlines()
    assert '"kind":"café"' in raw[1] and '"where":"Zürich"' in raw[1] and ", " not in raw[1]
    events = [json.loads(line) for line in raw]
    assert json.loads(raw[0])["created"].endswith("+00:00")
    assert [(e["event"], e.get("n"), e.get("steps")) for e in events if e["event"] in ("mission", "mission_end")] == [
        ("mission", 1, None), ("mission_end", 1, 1), ("mission", 2, None), ("mission_end", 2, 1)]
    assert events[-1] == {"event": "end", "lines": len(raw)}
