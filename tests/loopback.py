"""A real HTTP server on 127.0.0.1 for tests: canned answers by query, scripted faults first."""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qsl, urlsplit


@dataclass
class Reply:
    status: int = 200
    body: bytes = b""
    headers: dict[str, str] = field(default_factory=dict)
    delay: float = 0.0                 # seconds before answering
    send_bytes: int | None = None      # send only this much of the body (Content-Length says all)

    @classmethod
    def json(cls, obj, **kw) -> Reply:
        return cls(body=json.dumps(obj).encode(), headers={"Content-Type": "application/json"}, **kw)


def query_of(path: str) -> tuple[str, frozenset]:
    parts = urlsplit(path)
    return parts.path, frozenset(parse_qsl(parts.query))


class Loopback:
    """``routes``: {path with query: Reply} matched whatever the parameter order; ``faults``: replies
    served, in order, before any route; ``requests``: every path asked, with its headers."""

    def __init__(self, routes: dict[str, Reply] | None = None, faults: list[Reply] | None = None,
                 handler=None):
        self.routes = {query_of(k): v for k, v in (routes or {}).items()}
        self.faults = list(faults or [])
        self.requests: list[tuple[str, dict[str, str]]] = []
        self.lock = threading.Lock()
        self.custom = handler
        outer = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args):
                pass

            def do_GET(self):
                with outer.lock:
                    outer.requests.append((self.path, dict(self.headers)))
                    reply = outer.faults.pop(0) if outer.faults else None
                if reply is None and outer.custom is not None:
                    reply = outer.custom(self)
                    if reply is None:
                        return
                if reply is None:
                    reply = outer.routes.get(query_of(self.path), Reply(404, b'{"error": "not found"}'))
                time.sleep(reply.delay)
                try:
                    self.send_response(reply.status)
                    for k, v in reply.headers.items():
                        self.send_header(k, v)
                    self.send_header("Content-Length", str(len(reply.body)))
                    if reply.send_bytes is not None:
                        self.send_header("Connection", "close")
                    self.end_headers()
                    self.wfile.write(reply.body[:reply.send_bytes] if reply.send_bytes is not None else reply.body)
                    self.wfile.flush()
                except (BrokenPipeError, ConnectionResetError):
                    pass
                if reply.send_bytes is not None:
                    self.close_connection = True

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}"
        self.thread = threading.Thread(target=self.server.serve_forever, kwargs={"poll_interval": 0.02},
                                       daemon=True)

    def __enter__(self) -> Loopback:
        self.thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.server.shutdown()
        self.server.server_close()

    @property
    def paths(self) -> list[str]:
        return [p for p, _ in self.requests]
