"""One client connection: MalmoEnvServer's protocol state machine, with a world of its own.

Message handling follows ``MalmoEnvServer.java`` (REFERENCE.md section 7): the hello, then a
dispatch on the message's leading tag. Each connection holds its own mission, where Malmo has one
per Minecraft client; the token table (``tokens.py``) is shared as Malmo shares it.

With ``--clock free`` the world runs on the wall clock (``clock.py``): every message first runs
the ticks due, a Step returns the latest observation and a starting mission has no frame yet.

Departures of the stepped clock, all because its world only moves when stepped: a Step runs its commands and
ticks before it answers, so its frame and JSON describe the world after them; Peek and Step
answer at once where Malmo waits up to 3 s for a frame that a stepped world cannot produce
meanwhile (no mission yet, or a mission already over).
"""

from __future__ import annotations

import logging
import socket
import struct
import time
from dataclasses import dataclass

from mock_minecraft.blocks import BlockRegistry
from mock_minecraft.clock import FreeClock
from mock_minecraft.framing import HelloTimeout, MessageReader, PeerClosed, ProtocolError, frame, int_message
from mock_minecraft.mission import MissionRefused, NotAMission, parse_mission_init
from mock_minecraft.simulation import Mission, RunOptions, not_simulated
from mock_minecraft.tokens import TokenRegistry

log = logging.getLogger("mock_minecraft.session")

HELLO = b"<MalmoEnv0.37.0"
STEP_HEAD = len("<Step_>")
_STEP_REPLY = struct.Struct("!Idbb")
_EMPTY = frame(b"")
ENV_QUIT = "Env quit"          # the outcome MalmoEnvServer reports as a quit producer


@dataclass
class ServerContext:
    """What every session shares: block data, the token table and the run options."""
    registry: BlockRegistry
    tokens: TokenRegistry
    options: RunOptions


def numeric_value(char: str) -> int:
    """Java ``Character.getNumericValue`` for ASCII: digits 0-9, letters 10-35, else -1."""
    if char.isdigit() and char.isascii():
        return int(char)
    if char.isascii() and char.isalpha():
        return ord(char.lower()) - ord("a") + 10
    return -1


def parse_token(text: str, parts: int) -> tuple[str, list[int]]:
    """``experimentUID:role:reset[:agentCount]`` -> (uid, ints); ProtocolError if malformed."""
    fields = text.split(":")
    if len(fields) < parts:
        raise ProtocolError(f"token {text!r} has fewer than {parts} ':'-separated fields")
    try:
        return fields[0], [int(f) for f in fields[1:parts]]
    except ValueError:
        raise ProtocolError(f"token {text!r} has a non-integer field") from None


@dataclass
class EnvState:
    """The per-mission state MalmoEnvServer keeps (``EnvState``)."""
    mission: Mission | None = None
    token: str = ""
    done: bool = False
    #: True while the world holds a frame and JSON that no Step has returned yet.
    unconsumed: bool = False
    #: The wall-clock ticker with ``--clock free``; None: the world moves one Step at a time.
    clock: FreeClock | None = None


class Session:
    def __init__(self, sock: socket.socket, peer: str, number: int, context: ServerContext):
        self.sock = sock
        self.peer = peer
        self.name = f"connection {number}"
        self.context = context
        self.reader = MessageReader(sock, spin=context.options.spin_us / 1e6)
        self.state = EnvState()
        self.aborted = False
        #: free clock: until then a MissionInit is refused, as a client still ending its last mission
        self._dormant_at = 0.0

    # -- lifetime -----------------------------------------------------------------------------------
    def run(self) -> None:
        log.info("%s from %s opened", self.name, self.peer)
        reason, level = "closed by the client", logging.INFO
        try:
            self._check_hello()
            while True:
                self._dispatch(self.reader.read())
        except HelloTimeout as exc:
            reason, level = str(exc), logging.WARNING
        except PeerClosed as exc:
            reason = "the server is shutting down" if self.aborted else str(exc)
            level = logging.WARNING if exc.mid_message and not self.aborted else logging.INFO
        except ProtocolError as exc:
            reason, level = f"protocol error: {exc}", logging.WARNING
        except OSError as exc:
            reason, level = f"socket error: {exc}", logging.WARNING
        except Exception:                   # a bug in the mock: keep serving the others
            log.exception("%s: internal error", self.name)
            reason, level = "internal error (see above)", logging.ERROR
        finally:
            self._end_mission("the server is shutting down" if self.aborted else "the client disconnected")
            try:
                self.sock.close()
            except OSError:
                pass
            log.log(level, "%s closed: %s", self.name, reason)

    def abort(self) -> None:
        """Called at server shutdown: unblock this session's read."""
        self.aborted = True
        try:
            self.sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass

    def _check_hello(self) -> None:
        hello = self.reader.read_hello(self.context.options.hello_timeout or None)
        if not hello.startswith(HELLO):
            raise ProtocolError(f"bad hello {hello[:17]!r}: expected {HELLO.decode()}...")

    def _send(self, data: bytes) -> None:
        self.sock.sendall(data)

    # -- dispatch (the order of MalmoEnvServer 0.37.0's else-if chain) --------------------------------
    def _dispatch(self, data: bytes) -> None:
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            raise ProtocolError(f"message of {len(data)} bytes is not UTF-8 text") from None
        if text.startswith("<Step"):
            self._step(text)
        elif text.startswith("<Peek"):
            self._peek()
        elif text.startswith("<Init"):
            # One else-if chain in 0.37.0, so the connection goes on after the reply. (The 0.36
            # server's "if <Init> ...; if <Find> ... else unknown" fell through and dropped it.)
            self.context.tokens.reset()
            self._send(int_message(1))
        elif text.startswith("<Find"):
            self._find(text)
        elif text.startswith("<MissionInit"):
            self._mission_init(data)
        elif text.startswith("<Quit"):
            self._quit()
        elif text.startswith("<Exit"):
            log.info("%s: <Exit> received; Malmo would exit Minecraft, the mock keeps serving", self.name)
            self._send(int_message(1))
        elif text.startswith("<Close"):
            if len(text) < 15:
                raise ProtocolError(f"malformed <Close>: {text!r}")
            self.context.tokens.discard(text[7:len(text) - 8])
            self._send(int_message(1))
        elif text.startswith("<Status"):
            self._send(frame(b"{}"))
        elif text.startswith("<Echo"):
            self._send(frame(("<Echo>" + text + "</Echo>").encode("utf-8")))
        else:
            raise ProtocolError(f"unknown command {text[:40]!r}")

    def _find(self, text: str) -> None:
        if len(text) < 13:
            raise ProtocolError(f"malformed <Find>: {text!r}")
        experiment, (role, reset) = parse_token(text[6:len(text) - 7], 3)
        self._send(int_message(self.context.tokens.find(experiment, role, reset)))

    # -- missions -----------------------------------------------------------------------------------
    def _mission_init(self, xml: bytes) -> None:
        token_text = self.reader.read().decode("utf-8", errors="replace")
        experiment, (role, reset, agent_count) = parse_token(token_text, 4)
        my_token = f"{experiment}:{role}:{reset}"
        started = False
        try:
            spec = parse_mission_init(xml, role)
        except NotAMission as exc:
            raise ProtocolError(str(exc)) from None
        except MissionRefused as exc:
            log.warning("%s: mission refused (started flag 0): %s", self.name, exc)
            spec = None
        tokens = self.context.tokens
        if spec is not None:
            if self.state.mission is not None and not self.state.done and self.state.token == my_token:
                started = True            # "pre-started": the same token again
            else:
                started = self._start(spec, my_token, experiment, role, reset, agent_count)
        consumed = True
        if started and role == 0 and agent_count > 1:
            consumed = tokens.others_consumed(experiment, reset, agent_count)
        self._send(int_message(1 if started and consumed else 0) + _EMPTY)

    def _start(self, spec, token: str, experiment: str, role: int, reset: int, agent_count: int) -> bool:
        self._end_mission("a new MissionInit replaced it")
        if time.monotonic() < self._dormant_at:
            log.info("%s: mission refused (started flag 0): the last mission is still ending (Malmo's "
                     "MALMOBUSY); the client retries", self.name)
            return False
        tokens = self.context.tokens
        if role == 0:
            tokens.discard(f"{experiment}:0:{reset - 1}")
        missing = not_simulated(spec) if self.context.options.strict else []
        if missing:
            log.warning("%s: mission refused (started flag 0, --strict): not simulated by the mock: %s",
                        self.name, ", ".join(missing))
            return False
        try:
            mission = Mission(spec, self.context.registry, self.context.options, seed=token)
        except MissionRefused as exc:
            log.warning("%s: mission refused (started flag 0): %s", self.name, exc)
            return False
        except (KeyError, ValueError, AttributeError, TypeError) as exc:
            # Only a mission that skipped schema validation (no MALMO_XSD_PATH) gets here.
            log.warning("%s: mission refused (started flag 0): cannot build it: %r", self.name, exc)
            return False
        free = self.context.options.free_clock
        clock = FreeClock(mission, free, seed=token) if free is not None else None
        self.state = EnvState(mission=mission, token=token, unconsumed=True, clock=clock)
        tokens.mission_started(experiment, role, reset, agent_count)
        p = mission.player
        log.info("%s: mission started: %r, agent %s (role %d of %d) at (%.2f, %.2f, %.2f), %s, "
                 "%d blocks drawn, %d items, token %s", self.name, spec.summary, spec.agent.name, role,
                 agent_count, p.x, p.y, p.z, spec.generator.tag, len(mission.world.edits),
                 mission.items.count, token)
        if mission.not_simulated:
            log.warning("%s: not simulated by the mock (accepted, without effect), so this mission's world and "
                        "observations differ from Malmo's (--strict refuses such missions): %s",
                        self.name, ", ".join(mission.not_simulated))
        return True

    def _end_mission(self, why: str) -> None:
        """End the running mission, if any, for a reason outside the world (quit, disconnect)."""
        mission = self.state.mission
        if mission is not None and not self.state.done:
            mission.end(why)
            self._mission_over()

    def _mission_over(self) -> None:
        mission = self.state.mission
        self.state.done = True
        self.context.tokens.discard(self.state.token)
        free = self.context.options.free_clock
        if free is not None:
            self._dormant_at = time.monotonic() + free.start_delay / 2
        log.info("%s: mission ended after %d ticks: %s", self.name, mission.tick, mission.ended or "(no description)")

    def _quit(self) -> None:
        self._run_clock(wait=False)
        state = self.state
        was_done = state.done
        if state.mission is not None and not state.done:
            state.mission.end(ENV_QUIT)
            self._mission_over()
        self._send(int_message(1 if was_done else 0))

    # -- peek and step ------------------------------------------------------------------------------
    def _frame_now(self) -> bytes:
        """The frame message Malmo would hold now (empty when none is pending)."""
        state = self.state
        if state.mission is None or (state.done and not state.unconsumed):
            return _EMPTY
        if state.clock is not None and not state.clock.running:
            return _EMPTY                    # the world is still being generated
        return state.mission.frames.message

    def _run_clock(self, wait: bool = True) -> None:
        """Free clock: wait (up to 3 s, as Malmo waits for a frame) for a starting mission's first
        frame, then run the ticks due."""
        state = self.state
        if state.clock is None or state.done:
            return
        if not (state.clock.wait_for_first_frame() if wait else state.clock.running):
            return
        state.clock.catch_up()
        if state.mission is not None and state.mission.ended is not None:
            self._mission_over()

    def _peek(self) -> None:
        self._run_clock()
        self._send(self._frame_now() + frame(b"\x01" if self.state.done else b"\x00"))

    def _step(self, text: str) -> None:
        if len(text) < 2 * STEP_HEAD + 2:
            raise ProtocolError(f"malformed <Step>: {text[:40]!r}")
        actions = text[STEP_HEAD:len(text) - (STEP_HEAD + 2)]
        option = numeric_value(text[STEP_HEAD - 2])
        with_turn_key = option < 2
        with_info = option in (0, 2)
        step_key = self.reader.read() if with_turn_key else b""
        self._run_clock()
        state, mission = self.state, self.state.mission
        reward, info, sent, done, next_key = 0.0, "", 0, state.done, b""
        frame_message = self._frame_now()
        if mission is not None and not state.done:
            if step_key:
                next_key = step_key          # out of turn: no turn scheduler, so never its turn
            elif state.clock is not None and not state.clock.running:
                pass                         # no frame yet: sent 0, as Malmo after its 3 s wait
            else:
                if state.clock is not None:
                    state.clock.wait_for_unseen()
                info = mission.step(actions) if state.clock is None else state.clock.step(actions)
                sent = 1
                reward = mission.take_reward()
                state.unconsumed = False
                frame_message = mission.frames.message
                if mission.ended is not None:
                    done = True
                    self._mission_over()
        elif mission is not None:            # the mission is over: hand over what is left
            reward = mission.take_reward()
            if state.clock is not None:
                info = state.clock.take_unseen()
            elif state.unconsumed:
                info = mission.observation()
                state.unconsumed = False
        parts = [frame_message, _STEP_REPLY.pack(10, reward, 1 if done else 0, sent)]
        if with_info:
            parts.append(frame(info.encode("utf-8")))
        if with_turn_key:
            parts.append(frame(next_key))
        self._send(b"".join(parts))
