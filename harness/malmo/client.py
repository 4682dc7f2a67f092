"""The harness's MalmoEnv client: missions on one MalmoEnv service (a real Malmo 0.37 client or
``mock_minecraft``), with the same lifecycle as Malmo's own ``malmoenv`` package.

- ``connect`` retries with exponential backoff (tenacity) while the address does not answer (a
  client starting up), and ends in one clear error when nothing answers in time; a refused
  connection (nothing listens there) is that error at once.
- ``start_mission`` wraps the mission in a ``MissionInit``, sends it with a fresh token
  (``expUid:0:reset:1``, ``reset`` counting missions, as the server refuses a token twice), waits
  until the first frame arrives and returns the first observation.
- ``step`` sends commands (one message, ``\\n``-separated) and returns the observation JSON that
  came back, re-sending while the server says the command was not accepted (``sent`` 0), as
  Malmo's client does.
- ``recorder``: when set (a :class:`harness.malmo.record.Recorder`), every mission start, step
  and mission end is written to it; when None (the default) nothing is recorded.
"""

from __future__ import annotations

import logging
import math
import time
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from lxml import etree
from tenacity import RetryError, Retrying, retry_if_exception, stop_after_delay, wait_exponential

from clt_world.mission_terms import MALMO_NS
from harness.malmo.mission_ranges import MissionRanges, mission_ranges
from harness.malmo.observation import Observation, parse_observation
from harness.malmo.protocol import MALMO_VERSION, Connection, ConnectionRefused, ProtocolError, StepReply

if TYPE_CHECKING:
    from harness.malmo.record import Recorder

log = logging.getLogger(__name__)
NS = MALMO_NS
_CONNECTION_FIELDS = ("ClientIPAddress", "ClientMissionControlPort", "ClientCommandsPort", "AgentIPAddress",
                      "AgentMissionControlPort", "AgentVideoPort", "AgentDepthPort", "AgentLuminancePort",
                      "AgentObservationsPort", "AgentRewardsPort", "AgentColourMapPort")


class MalmoUnavailable(ConnectionError):
    """No MalmoEnv service answers at the address."""


class MissionError(RuntimeError):
    """A mission could not be started or broke while running."""


@dataclass(frozen=True)
class StepResult:
    observation: Observation   # the newest observation (the previous one again when none arrived)
    fresh: bool                # False when the server had no new observation JSON for this step
    done: bool
    reward: float


def mission_element(mission_xml: str) -> etree._Element:
    start = mission_xml.find("<Mission")
    if start < 0:
        raise MissionError("the mission XML has no <Mission> element")
    return etree.fromstring(mission_xml[start:].encode("utf-8"))


def mission_init_document(mission_xml: str, experiment_uid: str, role: int = 0,
                          mission: etree._Element | None = None) -> bytes:
    """The ``MissionInit`` message Malmo's clients send: the mission, then its experiment fields.
    (``mission``: the document already parsed; it is moved into the message.)"""
    mission = mission_element(mission_xml) if mission is None else mission
    root = etree.Element(f"{{{NS}}}MissionInit", nsmap={None: NS, "xsi": "http://www.w3.org/2001/XMLSchema-instance"},
                         SchemaVersion="", PlatformVersion=MALMO_VERSION)
    root.append(mission)
    etree.SubElement(root, f"{{{NS}}}ExperimentUID").text = experiment_uid
    etree.SubElement(root, f"{{{NS}}}ClientRole").text = str(role)
    conn = etree.SubElement(root, f"{{{NS}}}ClientAgentConnection")
    for name in _CONNECTION_FIELDS:
        etree.SubElement(conn, f"{{{NS}}}{name}").text = "127.0.0.1" if name.endswith("IPAddress") else "0"
    return etree.tostring(root)


def producer_names(mission: etree._Element) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(grid names, NearbyEntities range names) of a mission, to parse its observations by name."""
    grids = tuple(g.get("name") for g in mission.iter(f"{{{NS}}}Grid"))
    ranges = tuple(r.get("name") for r in mission.iter(f"{{{NS}}}Range"))
    return grids, ranges


def _time_limit_ticks(mission: etree._Element) -> int | None:
    """The game ticks after which ServerQuitFromTimeUp ends the mission (50 ms each), if it has one."""
    limits = [float(q.get("timeLimitMs", "nan")) for q in mission.iter(f"{{{NS}}}ServerQuitFromTimeUp")]
    limits = [t for t in limits if t == t]
    return math.ceil(min(limits) / 50.0) if limits else None


def _worth_waiting_for(exc: BaseException) -> bool:
    """A connection that timed out or broke may yet be answered; a refused one will not be."""
    return isinstance(exc, ProtocolError) and not isinstance(exc, ConnectionRefused)


class MalmoEnvClient:
    """Missions, one after another, on one MalmoEnv service."""

    def __init__(self, host: str, port: int, *, connect_timeout: float = 30.0, read_timeout: float = 60.0,
                 start_timeout: float = 180.0):
        self.host, self.port = host, port
        self.connect_timeout, self.read_timeout, self.start_timeout = connect_timeout, read_timeout, start_timeout
        self.experiment_uid = str(uuid.uuid4())
        self.resets = 0
        self.done = True
        self.steps = 0
        self.wait_seconds = 0.0   # wall time spent waiting on the server (for profiling)
        self._conn: Connection | None = None
        self._last = Observation()
        self._names: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())
        self.recorder: Recorder | None = None
        #: The running mission's ServerQuitFromTimeUp in game ticks (None: it has none).
        self.time_limit_ticks: int | None = None
        #: The running mission's observation grids and entity ranges, as its XML asks for them.
        self.ranges = MissionRanges({}, {})

    @property
    def address(self) -> str:
        return f"{self.host}:{self.port}"

    def connect(self) -> None:
        if self._conn is not None:
            return
        log.info("connecting to a MalmoEnv service at %s (waiting up to %g s)", self.address, self.connect_timeout)
        try:
            for attempt in Retrying(stop=stop_after_delay(self.connect_timeout),
                                    wait=wait_exponential(multiplier=0.1, max=3.0),
                                    retry=retry_if_exception(_worth_waiting_for), reraise=False):
                with attempt:
                    self._conn = Connection(self.host, self.port, min(self.connect_timeout, 10.0), self.read_timeout)
        except (RetryError, ConnectionRefused) as exc:
            last = exc.last_attempt.exception() if isinstance(exc, RetryError) else exc
            raise MalmoUnavailable(
                f"no Malmo at {self.address} — start Minecraft with launchClient.sh -port {self.port} -env, "
                f"or use --backend mock ({last})") from None
        log.debug("connected to MalmoEnv at %s", self.address)

    def _connection(self) -> Connection:
        self.connect()
        assert self._conn is not None
        return self._conn

    def start_mission(self, mission_xml: str) -> Observation:
        """Start a mission and return its first observation (after the first frame arrived)."""
        conn = self._connection()
        if not self.done:
            self.quit_mission()
        self.resets += 1
        token = f"{self.experiment_uid}:0:{self.resets}"
        mission = mission_element(mission_xml)
        self._names = producer_names(mission)
        self.time_limit_ticks = _time_limit_ticks(mission)
        self.ranges = mission_ranges(mission)
        document = mission_init_document(mission_xml, self.experiment_uid, mission=mission)
        deadline = time.monotonic() + self.start_timeout
        while True:
            started, _turn_key = conn.mission_init(document, f"{token}:1")
            if started:
                break
            if time.monotonic() > deadline:
                raise MissionError(f"{self.address} refused to start the mission for {self.start_timeout:g} s "
                                   "(started flag 0); the server log says why")
            time.sleep(1.0)
        self.done = False
        while True:  # the world loads before the first frame (seconds on a real client)
            frame, done = conn.peek()
            if frame or done:
                break
            if time.monotonic() > deadline:
                raise MissionError(f"{self.address}: no first frame within {self.start_timeout:g} s")
            time.sleep(0.1)
        self._last = Observation()
        result, reply = self._exchange(())
        if self.recorder is not None:
            self.recorder.mission(mission_xml, f"{token}:1", self.address, reply.info, reply.frame)
            if reply.done:
                self.recorder.mission_end("done")
        log.debug("mission %d started on %s", self.resets, self.address)
        return result.observation

    def step(self, commands: Sequence[str]) -> StepResult:
        """Send commands for this step and return the observation that came back."""
        if self.done:
            return StepResult(self._last, False, True, 0.0)
        result, reply = self._exchange(commands)
        if self.recorder is not None:
            self.recorder.step(commands, reply.info, reply.reward, reply.done, reply.sent, reply.frame)
            if reply.done:
                self.recorder.mission_end("done")
        return result

    def _exchange(self, commands: Sequence[str]) -> tuple[StepResult, StepReply]:
        conn = self._connection()
        text = "\n".join(commands)
        deadline = time.monotonic() + self.read_timeout
        while True:
            t0 = time.perf_counter()
            reply = conn.step(text, option=2)
            self.wait_seconds += time.perf_counter() - t0
            self.steps += 1
            if reply.sent or reply.done:
                break
            if time.monotonic() > deadline:
                raise MissionError(f"{self.address}: the server accepted no command for {self.read_timeout:g} s")
            time.sleep(0.05)
        self.done = reply.done
        fresh = bool(reply.info)
        if fresh:
            grids, ranges = self._names
            self._last = parse_observation(reply.info, grids, ranges)
        return StepResult(self._last, fresh, reply.done, reply.reward), reply

    def quit_mission(self, timeout: float = 30.0) -> None:
        """End the running mission (Malmo's ``<Quit/>`` until it reports done); on a broken
        connection there is nothing to say (the server ends the mission when it closes)."""
        if self.done or self._conn is None or self._conn.broken:
            self.done = True
            return
        deadline = time.monotonic() + timeout
        while not self._conn.quit():
            if time.monotonic() > deadline:
                raise MissionError(f"{self.address}: the mission did not end within {timeout:g} s of <Quit/>")
            # A real client ends the mission on its next tick; a stepped server needs a step for it.
            if self._conn.step("", option=2).done:
                break
        self.done = True
        if self.recorder is not None:
            self.recorder.mission_end("quit")

    def close(self) -> None:
        """Quit any running mission, release the token and close the connection."""
        if self._conn is None:
            return
        try:
            if self._conn.broken:
                return              # nothing more can be said on it (finally closes it)
            if not self.done:
                self.quit_mission()
            self._conn.close_token(f"{self.experiment_uid}:0:{self.resets}")
        except (ProtocolError, MissionError) as exc:
            log.warning("closing %s: %s", self.address, exc)
        finally:
            self._conn.close()
            self._conn = None
            self.done = True

    def __enter__(self) -> "MalmoEnvClient":
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
