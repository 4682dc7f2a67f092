"""The MalmoEnv wire protocol of the mock, over TCP against a real ``python -m mock_minecraft``."""

from __future__ import annotations

import fcntl
import os
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

import pytest

from mock_client import ROOT, Client, MockProcess, framed, start_mock
from mock_missions import FLOOR_Y, MissionParts, mission_init, representative_mission

FRAME_BYTES = 32 * 24 * 3


@pytest.fixture()
def mock():
    yield from start_mock()


@pytest.fixture()
def xml() -> bytes:
    return mission_init(representative_mission())


def test_startup_line_and_shutdown_on_sigterm(mock):
    assert f"listening on 127.0.0.1:{mock.port}" in mock.log_text()
    assert mock.stop() == 0
    assert "SIGTERM received" in mock.log_text()
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", mock.port), timeout=2)


def _blocked_writing_to_a_pipe(pid: int) -> bool:
    with open(f"/proc/{pid}/wchan") as f:
        return "pipe_write" in f.read()


def test_sigterm_while_the_listening_line_is_being_written_still_stops_the_server():
    # The mock's stderr is a pipe we filled ourselves, so its first log line ("listening on")
    # blocks in write(); SIGTERM arrives right there, inside logging, which swallows exceptions.
    read_end, write_end = os.pipe()
    fcntl.fcntl(write_end, 1031, 4096)                   # F_SETPIPE_SZ: one page
    os.set_blocking(write_end, False)
    try:
        while True:
            os.write(write_end, b"#" * 512)
    except BlockingIOError:
        pass
    os.set_blocking(write_end, True)
    proc = subprocess.Popen([sys.executable, "-m", "mock_minecraft", "--port", "0"], cwd=ROOT,
                            env=dict(os.environ, PYTHONUNBUFFERED="1"), stderr=write_end)
    os.close(write_end)
    output = bytearray()
    try:
        deadline = time.monotonic() + 30
        while not _blocked_writing_to_a_pipe(proc.pid):
            assert proc.poll() is None and time.monotonic() < deadline, "the mock never wrote its first line"
            time.sleep(0.01)
        proc.send_signal(signal.SIGTERM)
        def drain() -> None:
            while chunk := os.read(read_end, 65536):
                output.extend(chunk)

        reader = threading.Thread(target=drain)
        reader.start()
        assert proc.wait(10) == 0
        reader.join(10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        os.close(read_end)
    text = output.decode(errors="replace")
    assert "listening on" in text and "SIGTERM received: shutting down" in text
    assert "Logging error" not in text


def test_running_out_of_file_descriptors_does_not_stop_the_server():
    process = MockProcess(fd_limit=40)
    idle: list[socket.socket] = []
    try:
        idle = [socket.create_connection(("127.0.0.1", process.port), timeout=10) for _ in range(60)]
        process.wait_for_log("accept failed: .*Too many open files")
        for s in idle:
            s.close()
        process.wait_for_log("accepting connections again")
        with Client(process.port) as c:
            c.send("<Status/>")
            assert c.recv() == b"{}"
    finally:
        for s in idle:
            s.close()
        assert process.stop() == 0


@pytest.fixture()
def impatient_mock():
    yield from start_mock("--hello-timeout", "0.5")


def test_a_connection_without_a_hello_is_closed_after_the_hello_timeout(impatient_mock):
    with Client(impatient_mock.port, hello=b"") as silent, Client(impatient_mock.port, hello=b"") as slow:
        slow.sock.sendall(framed("<MalmoEnv0.37.0/>")[:9])     # part of a hello, then nothing
        assert silent.closed_by_server(timeout=20) and slow.closed_by_server(timeout=20)
    impatient_mock.wait_for_log(r"connection 1 closed: no hello within 0\.5 s")
    impatient_mock.wait_for_log(r"connection 2 closed: no hello within 0\.5 s")
    with Client(impatient_mock.port) as c:
        time.sleep(1.0)                    # after its hello a connection may be idle for as long as it likes
        c.send("<Status/>")
        assert c.recv() == b"{}"


@pytest.mark.parametrize("hello", [b"<MalmoEnv0.36.0/>", b"<HelloThere/>", b"", b"<MalmoEnv0.37.0/>xx"])
def test_bad_hello_closes_without_reply(mock, hello):
    with Client(mock.port, hello=b"") as c:
        c.send(hello)
        assert c.closed_by_server()
    mock.wait_for_log("protocol error: .*hello")


def test_hello_is_a_prefix_check(mock):
    with Client(mock.port, hello=b"<MalmoEnv0.37.0>") as c:
        c.send("<Status/>")
        assert c.recv() == b"{}"


def test_status_echo_exit_close(mock):
    with Client(mock.port) as c:
        c.send("<Status/>")
        assert c.recv() == b"{}"
        c.send("<Echo>hi</Echo>")
        assert c.recv() == b"<Echo><Echo>hi</Echo></Echo>"
        c.send("<Exit>x:0:1</Exit>")
        assert c.recv_int() == 1
        c.send("<Close>x:0:1</Close>")
        assert c.recv_int() == 1
        c.send("<Status/>")                  # still served: <Exit> does not stop the mock
        assert c.recv() == b"{}"
    mock.wait_for_log("<Exit> received")


def test_init_replies_1_clears_the_tokens_and_keeps_serving(mock, xml):
    with Client(mock.port) as head, Client(mock.port) as c:
        head.start(xml, "reinit:0:1:2")                 # registers reinit:1:1 for role 1
        c.send("<Init>reinit:0:1</Init>")
        assert c.recv_int() == 1
        c.send("<Status/>")                             # the connection stays open (0.37.0)
        assert c.recv() == b"{}"
        c.send("<Find>reinit:1:1</Find>")               # the token table was cleared: not found in 3 s
        assert c.recv_int() == 0


@pytest.mark.parametrize("size", [70_000, 100_000, 300_000])
def test_a_message_split_right_after_a_large_one_is_read_whole(mock, size):
    # The reader drops the consumed part of its buffer once that is over 64 KiB. Here the next
    # message's header (and 2 bytes of it) arrive with a large message, the rest only after the
    # large one was answered, i.e. while the server waits for it.
    with Client(mock.port) as c:
        echo = "<Echo>" + "x" * size + "</Echo>"
        status = framed("<Status/>")
        c.sock.sendall(framed(echo) + status[:6])
        assert c.recv() == ("<Echo>" + echo + "</Echo>").encode()
        c.sock.sendall(status[6:])
        c.sock.settimeout(10)
        assert c.recv() == b"{}"
        c.send("<Echo>after</Echo>")
        assert c.recv() == b"<Echo><Echo>after</Echo></Echo>"


def test_find_returns_the_port_for_another_role_of_a_started_mission(mock, xml):
    with Client(mock.port) as head, Client(mock.port) as other:
        head.start(xml, "multi:0:1:2")
        other.send("<Find>multi:1:1</Find>")
        assert other.recv_int() == mock.port


def test_mission_init_replies_started_and_empty_turn_key(mock, xml):
    with Client(mock.port) as c:
        assert c.mission_init(xml, "exp:0:1:1") == (1, b"")
    mock.wait_for_log(r"connection 1: mission started: 'representative test mission', agent Agent")


def test_file_world_generator_is_refused_cleanly(mock):
    file_world = representative_mission().replace(
        '<FlatWorldGenerator generatorString="3;7,2*3,2;1;village" forceReset="true"/>',
        '<FileWorldGenerator src="/saves/town"/>')
    with Client(mock.port) as c:
        assert c.mission_init(mission_init(file_world), "exp:0:1:1") == (0, b"")
        c.send("<Status/>")                   # the connection stays open
        assert c.recv() == b"{}"
    mock.wait_for_log("mission refused .*FileWorldGenerator")


def test_every_handler_and_draw_object_the_mock_does_not_simulate_is_named_in_one_warning(mock):
    extra = ('<ObservationFromRay/><ObservationFromHotBar/><SimpleCraftCommands/>'
             '<RewardForCollectingItem><Item type="diamond" reward="1"/></RewardForCollectingItem>'
             '<AgentQuitFromCollectingItem><Item type="diamond"/></AgentQuitFromCollectingItem>')
    entities = '<DrawEntity x="1" y="4" z="1" type="Pig"/><DrawEntity x="2" y="4" z="1" type="Cow"/>'
    maze = representative_mission(MissionParts(extra_handlers=extra, extra_drawing=entities)).replace(
        "<DrawingDecorator>",
        '<MazeDecorator><SizeAndPosition length="5" width="5" scale="1" yOrigin="3" zOrigin="0" height="2"/>'
        '<GapProbability variance="0.4">0.5</GapProbability><Seed>1</Seed><MaterialSeed>1</MaterialSeed>'
        '<AllowDiagonalMovement>false</AllowDiagonalMovement><StartBlock fixedToEdge="true" type="emerald_block" '
        'height="1"/><EndBlock fixedToEdge="true" type="lapis_block" height="1"/><PathBlock type="stone" height="1"/>'
        '<FloorBlock type="glowstone"/><GapBlock type="stone" height="2"/></MazeDecorator><DrawingDecorator>', 1)
    with Client(mock.port) as c:
        assert c.mission_init(mission_init(maze), "exp:0:1:1") == (1, b"")
        assert c.step("craft stick").sent == 1
    line = mock.wait_for_log("not simulated by the mock")
    assert "WARNING" in line and line.rstrip().endswith(
        ": MazeDecorator, DrawEntity x2, ObservationFromRay, ObservationFromHotBar, SimpleCraftCommands, "
        "RewardForCollectingItem, AgentQuitFromCollectingItem")
    assert mock.log_text().count("not simulated") == 1


def _maze_mission() -> bytes:
    """A mission whose world the mock cannot build: a MazeDecorator (as Malmo's mazerunner.xml)."""
    return mission_init(representative_mission().replace(
        "<DrawingDecorator>",
        '<MazeDecorator><SizeAndPosition length="5" width="5" scale="1" yOrigin="3" zOrigin="0" height="2"/>'
        '<GapProbability variance="0.4">0.5</GapProbability><Seed>1</Seed><MaterialSeed>1</MaterialSeed>'
        '<AllowDiagonalMovement>false</AllowDiagonalMovement><StartBlock fixedToEdge="true" type="emerald_block" '
        'height="1"/><EndBlock fixedToEdge="true" type="lapis_block" height="1"/><PathBlock type="stone" height="1"/>'
        '<FloorBlock type="glowstone"/><GapBlock type="stone" height="2"/></MazeDecorator><DrawingDecorator>', 1))


def test_the_default_warning_says_the_world_differs_from_malmos(mock):
    with Client(mock.port) as c:
        assert c.mission_init(_maze_mission(), "exp:0:1:1") == (1, b"")
    line = mock.wait_for_log("not simulated by the mock")
    assert "differ from Malmo's" in line and "--strict" in line and line.rstrip().endswith(": MazeDecorator")


def test_strict_refuses_a_mission_it_cannot_build_naming_what_is_not_simulated(xml):
    strict = MockProcess("--strict")
    try:
        with Client(strict.port) as c:
            assert c.mission_init(_maze_mission(), "exp:0:1:1") == (0, b"")
            c.send("<Status/>")                   # refused, but the connection stays open
            assert c.recv() == b"{}"
            c.start(xml, "exp:0:2:1")             # a mission it simulates fully still runs
            assert c.step("move 1").sent == 1
        line = strict.wait_for_log("mission refused")
        assert "--strict" in line and line.rstrip().endswith("not simulated by the mock: MazeDecorator")
        assert "mission started" in strict.wait_for_log("mission started")
    finally:
        assert strict.stop() is not None


def test_a_fully_simulated_mission_has_no_such_warning_and_default_ground_is_named(mock, xml):
    default_ground = representative_mission().replace(
        '<FlatWorldGenerator generatorString="3;7,2*3,2;1;village" forceReset="true"/>',
        '<DefaultWorldGenerator seed="1"/>').replace('y="4" z="0.5"', 'y="64" z="0.5"')
    with Client(mock.port) as c:
        c.start(xml, "full:0:1:1")
        c.start(mission_init(default_ground), "full:0:2:1")
    mock.wait_for_log("connection 1: mission started: .*DefaultWorldGenerator")
    line = mock.wait_for_log("not simulated by the mock")
    assert line.rstrip().endswith(": DefaultWorldGenerator (flat ground instead)")
    assert mock.log_text().count("not simulated") == 1


def test_comments_inside_text_elements_do_not_cut_their_text(mock):
    commented = (representative_mission(MissionParts(ms_per_tick=20))
                 .replace("<MsPerTick>20</MsPerTick>", "<MsPerTick><!-- fast -->20</MsPerTick>")
                 .replace("<Width>32</Width>", "<Width>3<!--x-->2</Width>")
                 .replace("<StartTime>6000</StartTime>", "<StartTime><!-- dawn -->6<?pi x?>000</StartTime>")
                 .replace("<Name>Agent</Name>", "<Name><!--n-->Agent</Name>"))
    with Client(mock.port) as c:
        assert c.mission_init(mission_init(commented), "comments:0:1:1") == (1, b"")
        reply = c.step("")
    assert len(reply.frame) == 32 * 24 * 3
    assert (reply.obs["Name"], reply.obs["item_obs"][0]["name"], reply.obs["WorldTime"]) == ("Agent", "Agent", 6000)


def test_schema_invalid_mission_is_refused(mock):
    broken = representative_mission().replace("<Name>Agent</Name>", "")
    with Client(mock.port) as c:
        assert c.mission_init(mission_init(broken), "exp:0:1:1") == (0, b"")
    mock.wait_for_log("mission refused .*schema")


def test_valid_and_invalid_missions_from_many_connections_at_once_are_all_answered(mock):
    # One schema object serves every connection: its error log must not be read while another
    # connection's validation is under way.
    blocks = [(x, FLOOR_Y + 3, z, "stone") for x in range(-30, 30) for z in range(-15, 15)]
    good = representative_mission(MissionParts(blocks=blocks))
    bad = good.replace("<Name>Agent</Name>", "")
    documents = {1: mission_init(good), 0: mission_init(bad)}
    answers: list[tuple[int, int]] = []
    failures: list[BaseException] = []

    def client(k: int) -> None:
        try:
            with Client(mock.port) as c:
                for i in range(16):
                    expected = (i + k) % 2
                    answers.append((expected, c.mission_init(documents[expected], f"many{k}:0:{i + 1}:1")[0]))
        except BaseException as exc:        # noqa: BLE001 - reported below
            failures.append(exc)

    threads = [threading.Thread(target=client, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert not failures and len(answers) == 8 * 16, f"{failures}; the mock's log:\n{mock.log_text()[-4000:]}"
    assert all(expected == got for expected, got in answers)
    assert "internal error" not in mock.log_text()


@pytest.mark.parametrize("document", [b"<MissionInit><oops", b"<MissionInit xmlns='urn:other'/>"])
def test_mission_init_that_is_not_a_mission_closes_the_connection(mock, document):
    with Client(mock.port) as c:
        c.send(document, "exp:0:1:1")
        assert c.closed_by_server()
    mock.wait_for_log("protocol error")


def test_malformed_token_closes_the_connection(mock, xml):
    with Client(mock.port) as c:
        c.send(xml, "exp:zero")
        assert c.closed_by_server()


def test_peek_before_during_and_after_a_mission(mock, xml):
    with Client(mock.port) as c:
        assert c.peek() == (b"", 0)
        c.start(xml)
        frame, done = c.peek()
        assert (len(frame), set(frame), done) == (FRAME_BYTES, {0}, 0)
        assert c.quit() == 0
        assert c.quit() == 1
        assert c.peek()[1] == 1


def test_step_before_any_mission(mock):
    with Client(mock.port) as c:
        reply = c.step("move 1")
        assert (reply.frame, reply.reward, reply.done, reply.sent, reply.info, reply.turn_key) == \
            (b"", 0.0, 0, 0, "", b"")


@pytest.mark.parametrize("option, has_info, has_key", [(0, True, True), (1, False, True), (2, True, False),
                                                       (3, False, False)])
def test_step_reply_layouts(mock, xml, option, has_info, has_key):
    with Client(mock.port) as c:
        c.start(xml)
        reply = c.step("move 1", option=option)
        assert len(reply.frame) == FRAME_BYTES and reply.sent == 1 and reply.done == 0
        assert (reply.info is not None) == has_info and (reply.turn_key is not None) == has_key
        if has_info:
            assert reply.obs["TotalTime"] == 1
        c.send("<Status/>")                   # nothing left unread: the reply had exactly that layout
        assert c.recv() == b"{}"


def test_step_reply_is_one_10_byte_dbb_message(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        c.send("<Step3></Step3 >")
        assert len(c.recv()) == FRAME_BYTES
        assert len(c.recv()) == 10


def test_several_commands_in_one_step(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        obs = c.step("turn 1\ntpx 7.5\nsetPitch 30").obs
        assert (obs["Yaw"], obs["XPos"], obs["Pitch"]) == (24.0, 7.5, 30.0)


def test_a_turn_key_when_none_was_issued_is_out_of_turn(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        reply = c.step("move 1", option=0, turn_key=b"KEY")
        assert (reply.sent, reply.info, reply.turn_key, len(reply.frame)) == (0, "", b"KEY", FRAME_BYTES)


def test_commands_a_mission_did_not_enable_are_accepted_but_ignored(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        reply = c.step("movenorth 1\ncraft stick\nbogus 3")
        assert reply.sent == 1 and (reply.obs["XPos"], reply.obs["ZPos"]) == (0.5, 0.5)


def test_after_done_steps_answer_done_and_not_sent(mock):
    quick = mission_init(representative_mission(MissionParts(time_limit_ms=100)))
    with Client(mock.port) as c:
        c.start(quick)
        assert c.step("move 1").done == 0
        last = c.step("move 1")
        assert (last.done, last.sent, len(last.frame)) == (1, 1, FRAME_BYTES)
        assert last.obs["TotalTime"] == 2
        after = c.step("move 1")
        assert (after.frame, after.done, after.sent, after.info) == (b"", 1, 0, "")
        assert c.quit() == 1
    mock.wait_for_log("mission ended after 2 ticks: time up")


def test_quit_before_the_first_step_leaves_the_first_frame_to_collect(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        assert c.quit() == 0
        first = c.step("")
        assert (len(first.frame), first.done, first.sent) == (FRAME_BYTES, 1, 0)
        assert first.obs["TotalTime"] == 0
        assert list(first.obs)[20:22] == ["item_obs", "block_obs"]    # every producer, NearbyEntities too
        assert c.step("").frame == b""


def test_several_missions_in_a_row_on_one_connection(mock, xml):
    with Client(mock.port) as c:
        for reset in range(1, 4):
            c.start(xml, f"exp:0:{reset}:1")
            obs = c.step("tpx 3.5").obs
            assert (obs["XPos"], obs["TotalTime"]) == (3.5, 1)
            while c.quit() != 1:
                pass
    mock.wait_for_count("mission started", 3)
    assert mock.log_text().count("mission started") == 3


def test_a_new_mission_init_replaces_a_running_mission(mock, xml):
    with Client(mock.port) as c:
        c.start(xml, "exp:0:1:1")
        c.step("tpx 9.5")
        c.start(xml, "exp:0:2:1")
        assert c.step("").obs["XPos"] == 0.5
    mock.wait_for_log("mission ended after 1 ticks: a new MissionInit replaced it")


def test_reconnect_after_disconnect(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        c.step("move 1")
    mock.wait_for_log("mission ended after 1 ticks: the client disconnected")
    with Client(mock.port) as c:
        c.start(xml)
        assert c.step("").obs["TotalTime"] == 1


def test_two_clients_at_once_have_separate_worlds(mock, xml):
    with Client(mock.port) as a, Client(mock.port) as b:
        a.start(xml)
        b.start(xml)
        for _ in range(5):
            ra = a.step("tpx 5.5").obs
            rb = b.step("move 1").obs
        assert ra["XPos"] == 5.5 and ra["ZPos"] == 0.5
        assert rb["XPos"] == 0.5 and rb["ZPos"] > 0.5 and ra["TotalTime"] == rb["TotalTime"] == 5


@pytest.mark.parametrize("garbage, then_leave", [
    (framed("<Bogus/>"), False),                          # unknown tag
    (framed(b"\xff\xfe\x00garbage"), False),              # not UTF-8
    (struct.pack("!I", 64 * 1024 * 1024 + 1), False),     # over the length limit
    (framed("<Step0>x</Step0 >")[:-3], True),             # vanishes mid-message
    (framed("<Step0>"), False),                           # too short to be a Step
], ids=["unknown-tag", "not-utf8", "too-long", "vanishes", "short-step"])
def test_bad_input_closes_only_that_connection(mock, xml, garbage, then_leave):
    with Client(mock.port) as good, Client(mock.port) as bad:
        good.start(xml)
        bad.sock.sendall(garbage)
        if then_leave:
            bad.sock.shutdown(socket.SHUT_WR)
        assert bad.closed_by_server()
        assert good.step("move 1").sent == 1
    mock.wait_for_log("connection 2 closed: (protocol error|the client vanished)")


def test_log_has_one_line_per_connection_event(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        c.quit()
    mock.wait_for_log("connection 1 closed: closed by the client")
    text = mock.log_text()
    assert text.count("connection 1 from") == 1 and text.count("connection 1: mission started") == 1
    assert text.count("connection 1: mission ended after 0 ticks: Env quit") == 1


def test_the_same_token_again_does_not_restart_the_mission(mock, xml):
    with Client(mock.port) as c:
        c.start(xml, "same:0:1:1")
        c.step("tpx 6.5")
        c.start(xml, "same:0:1:1")            # Malmo: "pre-started", answered 1, nothing restarts
        obs = c.step("").obs
        assert (obs["XPos"], obs["TotalTime"]) == (6.5, 2)
    assert mock.log_text().count("mission started") == 1


def test_sigterm_with_a_mission_running_ends_it_and_closes_the_connection(mock, xml):
    with Client(mock.port) as c:
        c.start(xml)
        c.step("move 1")
        assert mock.stop() == 0
        assert c.closed_by_server()
    text = mock.log_text()
    assert "mission ended after 1 ticks: the server is shutting down" in text
    assert "connection 1 closed: the server is shutting down" in text


@pytest.fixture()
def sleeping_mock():
    yield from start_mock("--spin-us", "0")


def test_without_polling_reads_block_and_work_the_same(sleeping_mock, xml):
    with Client(sleeping_mock.port) as c, Client(sleeping_mock.port) as bad:
        c.start(xml)
        assert c.step("tpx 2.5").obs["XPos"] == 2.5
        bad.send("<Bogus/>")
        assert bad.closed_by_server()
        assert c.step("").obs["TotalTime"] == 2


@pytest.fixture()
def schemaless_mock(monkeypatch):
    monkeypatch.delenv("MALMO_XSD_PATH", raising=False)
    yield from start_mock()


def test_without_schemas_a_broken_handler_is_refused_not_fatal(schemaless_mock, xml):
    broken = mission_init(representative_mission().replace('<Grid name="block_obs">', '<Grid>'))
    with Client(schemaless_mock.port) as c:
        assert c.mission_init(broken, "broken:0:1:1") == (0, b"")
        c.start(xml, "fine:0:2:1")
    schemaless_mock.wait_for_log(r"mission refused .*cannot build it: KeyError\('name'\)")


def test_multi_agent_head_waits_for_the_other_role_to_find_its_new_token(mock, xml):
    with Client(mock.port) as head, Client(mock.port) as joiner:
        head.start(xml, "team:0:1:2")                       # registers team:1:1 for role 1
        found: list[int] = []
        joiner.send("<Find>team:1:2</Find>")                 # drops team:1:1, waits for team:1:2
        waiter = threading.Thread(target=lambda: found.append(joiner.recv_int()))
        waiter.start()
        assert head.mission_init(xml, "team:0:2:2") == (1, b"")
        waiter.join(10)
        assert found == [mock.port]
