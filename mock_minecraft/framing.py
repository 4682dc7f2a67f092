"""MalmoEnv framing: every message is a 4-byte big-endian length, then that many bytes.

The reader buffers what ``recv`` returns, so a client that writes a whole step in one packet
costs one system call, and Malmo's own client (two ``sendall`` calls per message, Nagle on) is
acknowledged at once: TCP_QUICKACK is re-armed before every read, as Linux clears it.
"""

from __future__ import annotations

import socket
import struct
import time

#: Longest message accepted (a MissionInit with a large DrawingDecorator is a few MiB).
MAX_MESSAGE = 64 * 1024 * 1024
#: The hello may be 1..17 bytes: "<MalmoEnv" plus 8 (MalmoEnvServer.checkHello).
MAX_HELLO = len("<MalmoEnv") + 8
_LENGTH = struct.Struct("!I")
_QUICKACK = getattr(socket, "TCP_QUICKACK", None)
_DONTWAIT = getattr(socket, "MSG_DONTWAIT", 0)


class ProtocolError(Exception):
    """The peer broke the protocol; the connection is closed."""


class HelloTimeout(ProtocolError):
    """No complete hello within the allowed time."""


class PeerClosed(ProtocolError):
    """The peer went away (``mid_message`` if it left part of a message behind)."""

    def __init__(self, mid_message: bool):
        super().__init__("the client vanished in the middle of a message" if mid_message else "closed by the client")
        self.mid_message = mid_message


def frame(data: bytes) -> bytes:
    """One message: length prefix + data."""
    return _LENGTH.pack(len(data)) + data


def int_message(value: int) -> bytes:
    """A 4-byte int reply (started flag, Quit/Close/Init/Exit result, Find port)."""
    return _LENGTH.pack(4) + struct.pack("!i", value)


def tune(sock: socket.socket) -> None:
    """No Nagle on our replies; immediate ACKs for the client's."""
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    if _QUICKACK is not None:
        sock.setsockopt(socket.IPPROTO_TCP, _QUICKACK, 1)


class MessageReader:
    """Reads messages; ``spin`` seconds of polling precede each blocking read (see ``_poll``)."""

    def __init__(self, sock: socket.socket, limit: int = MAX_MESSAGE, spin: float = 0.0):
        self.sock = sock
        self.limit = limit
        self.spin = spin if _DONTWAIT else 0.0
        self._buf = bytearray()
        self._pos = 0

    def _poll(self) -> bytes | None:
        """Poll without blocking for up to ``spin`` s. A client that answers within that time
        finds this thread awake: on a VM, waking a sleeping CPU costs tens of microseconds."""
        deadline = time.perf_counter() + self.spin
        while True:
            try:
                return self.sock.recv(65536, _DONTWAIT)
            except BlockingIOError:
                if time.perf_counter() >= deadline:
                    return None

    def _fill(self) -> None:
        if _QUICKACK is not None:
            self.sock.setsockopt(socket.IPPROTO_TCP, _QUICKACK, 1)
        chunk = self._poll() if self.spin else None
        if chunk is None:
            chunk = self.sock.recv(65536)   # below malloc's mmap threshold: no page faults per read
        if not chunk:
            raise PeerClosed(mid_message=len(self._buf) > self._pos)
        if self._pos == len(self._buf):
            self._buf[:] = chunk
            self._pos = 0
        else:
            if self._pos > 65536:
                del self._buf[:self._pos]
                self._pos = 0
            self._buf += chunk

    def read(self, limit: int | None = None) -> bytes:
        """The next message's bytes; ProtocolError if its length is over ``limit``."""
        limit = self.limit if limit is None else limit
        while len(self._buf) - self._pos < 4:
            self._fill()
        (length,) = _LENGTH.unpack_from(self._buf, self._pos)
        if length > limit:
            raise ProtocolError(f"message length {length} is over the limit of {limit} bytes")
        # _fill may drop the consumed prefix of the buffer (and move _pos), so the message's
        # place is worked out only once all of it is in.
        while len(self._buf) - self._pos < 4 + length:
            self._fill()
        start = self._pos + 4
        self._pos = start + length
        return bytes(self._buf[start:self._pos])

    def read_hello(self, timeout: float | None = None) -> bytes:
        """The hello; HelloTimeout unless all of it arrives within ``timeout`` s (None: no limit)."""
        deadline = None if timeout is None else time.monotonic() + timeout

        def fill() -> None:
            if deadline is not None:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise HelloTimeout(f"no hello within {timeout:g} s")
                self.sock.settimeout(left)
            try:
                self._fill()
            except TimeoutError:
                raise HelloTimeout(f"no hello within {timeout:g} s") from None

        try:
            while len(self._buf) - self._pos < 4:
                fill()
            (length,) = _LENGTH.unpack_from(self._buf, self._pos)
            if not 1 <= length <= MAX_HELLO:
                raise ProtocolError(f"hello length {length} is not 1..{MAX_HELLO}")
            while len(self._buf) - self._pos < 4 + length:
                fill()
        finally:
            if deadline is not None:
                self.sock.settimeout(None)
        return self.read()
