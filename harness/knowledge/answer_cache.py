"""Every ConceptNet API answer, stored in SQLite under its normalised request.

The key is the request's path with its query parameters sorted, so the same question asked
in another parameter order, or reached through another page's ``nextPage`` link, is one
entry, and a second run asks the server nothing.
"""

from __future__ import annotations

import json
import sqlite3
import time
from pathlib import Path
from urllib.parse import parse_qsl, urlencode, urlsplit

_SCHEMA = "CREATE TABLE IF NOT EXISTS answers (request TEXT PRIMARY KEY, body TEXT NOT NULL, fetched REAL NOT NULL)"


def request_key(path: str, params: dict[str, object] | None = None) -> str:
    """``/query?b=2&a=1`` and ``("/query", {"a": 1, "b": 2})`` -> ``/query?a=1&b=2``."""
    parts = urlsplit(path)
    pairs = parse_qsl(parts.query, keep_blank_values=True) + [(k, str(v)) for k, v in (params or {}).items()]
    return parts.path + ("?" + urlencode(sorted(pairs), safe="/") if pairs else "")


class AnswerCache:
    def __init__(self, path: Path | str):
        self.path = Path(path)
        if str(path) != ":memory:":
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self._db = sqlite3.connect(str(path), check_same_thread=False)
        self._db.execute(_SCHEMA)

    def get(self, key: str) -> dict | None:
        row = self._db.execute("SELECT body FROM answers WHERE request = ?", (key,)).fetchone()
        return None if row is None else json.loads(row[0])

    def put(self, key: str, answer: dict) -> None:
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO answers VALUES (?, ?, ?)",
                             (key, json.dumps(answer, separators=(",", ":")), time.time()))

    def __len__(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM answers").fetchone()[0]

    def close(self) -> None:
        self._db.close()
