"""The MalmoEnv wire protocol (Malmo 0.37), request by request, over one TCP connection.

Every message is a 4-byte big-endian length and that many bytes. A connection opens with the
hello ``<MalmoEnv0.37.0/>`` (no reply). Requests and their replies, as Malmo's
``MalmoEnvServer.java`` writes them:

- MissionInit XML, then the token ``expUid:role:reset:agentCount`` -> int started, turn key;
- ``<Peek/>`` -> frame, 1-byte done;
- ``<StepN>cmds</StepN >`` (+ turn key when N < 2) -> frame, ``!dbb`` reward/done/sent,
  info JSON when N in {0, 2}, next turn key when N < 2;
- ``<Quit/>``, ``<Close>tok</Close>``, ``<Init>tok</Init>``, ``<Exit>tok</Exit>``, ``<Find>tok</Find>``
  -> int; ``<Status/>`` -> string.

Each request is sent with a single ``sendall`` (length and body together) on a socket with
``TCP_NODELAY``, so no message waits on Nagle's algorithm; every read has a timeout.
"""

from __future__ import annotations

import socket
import struct
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

MALMO_VERSION = "0.37.0"
MAX_MESSAGE = 256 * 1024 * 1024  # a frame of a large VideoProducer fits; anything bigger is a broken peer


class ProtocolError(ConnectionError):
    """The peer broke the protocol, closed the connection or did not answer in time."""


class ConnectionRefused(ProtocolError):
    """Nothing listens at the address: the host said so at once (no point waiting for an answer)."""


@dataclass(frozen=True)
class StepReply:
    frame: bytes
    reward: float
    done: bool
    sent: bool
    info: str        # the observation JSON ("" when none arrived since the last step)
    turn_key: str


class Connection:
    """One MalmoEnv connection: framing and the request/reply pairs, nothing more."""

    def __init__(self, host: str, port: int, connect_timeout: float, read_timeout: float):
        self.address = f"{host}:{port}"
        self.read_timeout = read_timeout
        self.broken = False   # set once the peer broke the protocol or the connection failed
        try:
            self._sock = socket.create_connection((host, port), timeout=connect_timeout)
        except OSError as exc:
            error = ConnectionRefused if isinstance(exc, ConnectionRefusedError) else ProtocolError
            raise error(f"cannot connect to {self.address}: {exc.strerror or exc}") from exc
        self._sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._sock.settimeout(read_timeout)
        self._buffer = bytearray()
        self._send(f"<MalmoEnv{MALMO_VERSION}/>".encode())

    # -- framing -------------------------------------------------------------------------
    def _send(self, *bodies: bytes) -> None:
        payload = b"".join(struct.pack("!I", len(b)) + b for b in bodies)
        try:
            self._sock.sendall(payload)
        except OSError as exc:
            self.broken = True
            raise ProtocolError(f"{self.address}: send failed: {exc}") from exc

    def _recv_exact(self, n: int) -> bytes:
        """n bytes, from what the last ``recv`` brought beyond the previous message first (a
        step's reply is four messages: usually one ``recv`` for all of them)."""
        buf = self._buffer
        while len(buf) < n:
            try:
                chunk = self._sock.recv(max(65536, n - len(buf)))
            except socket.timeout:
                self.broken = True
                raise ProtocolError(f"{self.address}: no reply within {self.read_timeout:g} s") from None
            except OSError as exc:
                self.broken = True
                raise ProtocolError(f"{self.address}: receive failed: {exc}") from exc
            if not chunk:
                self.broken = True
                raise ProtocolError(f"{self.address}: connection closed by the server")
            buf += chunk
        out = bytes(buf[:n])
        del buf[:n]
        return out

    def _recv(self) -> bytes:
        head = self._recv_exact(4)
        (length,) = struct.unpack("!I", head)
        if length > MAX_MESSAGE:
            raise self._not_malmo_env(head, f"a length prefix of {length} bytes")
        return self._recv_exact(length) if length else b""

    def _recv_int(self) -> int:
        body = self._recv()
        if len(body) != 4:
            raise self._not_malmo_env(body, f"a {len(body)}-byte reply where a 4-byte int belongs")
        return struct.unpack("!i", body)[0]

    def _not_malmo_env(self, head: bytes, what: str) -> ProtocolError:
        """The error for a peer that answers in another protocol (an HTTP server, say), quoting
        the start of what it sent."""
        self.broken = True
        head += bytes(self._buffer[:60])            # what the last recv brought beyond it
        if len(head) < 64:
            self._sock.settimeout(0.2)
            try:
                head += self._sock.recv(60)
            except OSError:
                pass
        quoted = "".join(chr(b) if 32 <= b < 127 else "." for b in head[:64])
        return ProtocolError(f"{self.address} is not a MalmoEnv service: it answered {quoted!r} ({what}); "
                             "check the host and port (Malmo serves MalmoEnv after launchClient.sh -port P -env)")

    # -- requests ------------------------------------------------------------------------
    @contextmanager
    def _request(self) -> Iterator[None]:
        """One request and its whole reply. Whatever stops it half way (an error, a signal) leaves
        the connection broken: what would come next on it is unknowable."""
        try:
            yield
        except BaseException:
            self.broken = True
            raise

    def mission_init(self, mission_init_xml: bytes, token: str) -> tuple[bool, str]:
        with self._request():
            self._send(mission_init_xml, token.encode())
            started = self._recv_int()
            return started == 1, self._recv().decode("utf-8", "replace")

    def peek(self) -> tuple[bytes, bool]:
        with self._request():
            self._send(b"<Peek/>")
            frame = self._recv()
            done = self._recv()
            if len(done) != 1:
                raise ProtocolError(f"{self.address}: Peek done flag has {len(done)} bytes, expected 1")
            return frame, done != b"\x00"

    def step(self, commands: str, option: int = 0, turn_key: str = "") -> StepReply:
        if option not in (0, 1, 2, 3):
            raise ValueError(f"step option {option} is not 0..3")
        message = f"<Step{option}>{commands}</Step{option} >".encode()
        with_turn_key, with_info = option < 2, option in (0, 2)
        with self._request():
            if with_turn_key:
                self._send(message, turn_key.encode())
            else:
                self._send(message)
            frame = self._recv()
            status = self._recv()
            if len(status) != 10:
                raise ProtocolError(f"{self.address}: Step status has {len(status)} bytes, expected 10")
            reward, done, sent = struct.unpack("!dbb", status)
            info = self._recv().decode("utf-8", "replace") if with_info else ""
            key = self._recv().decode("utf-8", "replace") if with_turn_key else ""
            return StepReply(frame, reward, done == 1, sent == 1, info, key)

    def quit(self) -> bool:
        """Ask the mission to end; True when it already has (done)."""
        with self._request():
            self._send(b"<Quit/>")
            return self._recv_int() == 1

    def close_token(self, token: str) -> bool:
        with self._request():
            self._send(f"<Close>{token}</Close>".encode())
            return self._recv_int() == 1

    def status(self) -> str:
        with self._request():
            self._send(b"<Status/>")
            return self._recv().decode("utf-8", "replace")

    def close(self) -> None:
        try:
            self._sock.close()
        except OSError:
            pass
