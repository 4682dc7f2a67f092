"""Every ConceptNet API answer, stored in SQLite under its normalised request.

The key is the request's path with its query parameters sorted, so the same question asked
in another parameter order, or reached through another page's ``nextPage`` link, is one
entry, and a second run asks the server nothing.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path
from urllib.parse import parse_qsl, urlencode, urlsplit

from harness.knowledge.sqlite_file import open_cache

log = logging.getLogger(__name__)
_SCHEMA = "CREATE TABLE IF NOT EXISTS answers (request TEXT PRIMARY KEY, body TEXT NOT NULL, fetched REAL NOT NULL)"


def request_key(path: str, params: dict[str, object] | None = None) -> str:
    """``/query?b=2&a=1`` and ``("/query", {"a": 1, "b": 2})`` -> ``/query?a=1&b=2``."""
    parts = urlsplit(path)
    pairs = parse_qsl(parts.query, keep_blank_values=True) + [(k, str(v)) for k, v in (params or {}).items()]
    return parts.path + ("?" + urlencode(sorted(pairs), safe="/") if pairs else "")


class AnswerCache:
    """``recovered_from``: where an unreadable file at ``path`` was moved (a fresh cache replaced
    it); ``dropped``: requests whose stored answer was unreadable and was removed."""

    def __init__(self, path: Path | str):
        self.path = Path(path)
        if str(path) != ":memory:":
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self._db, self.recovered_from = open_cache(path, _SCHEMA, "the ConceptNet answer cache")
        self.dropped: set[str] = set()

    def get(self, key: str) -> dict | None:
        row = self._db.execute("SELECT body FROM answers WHERE request = ?", (key,)).fetchone()
        if row is None:
            return None
        try:
            answer = json.loads(row[0])
            if isinstance(answer, dict):
                return answer
        except (TypeError, ValueError):
            pass
        log.warning("the ConceptNet answer cache %s holds an unreadable answer for %s; removed it (the rest "
                    "of the cache stays)", self.path, key)
        with self._db:
            self._db.execute("DELETE FROM answers WHERE request = ?", (key,))
        self.dropped.add(key)
        return None

    def damage(self, key: str) -> str:
        """What became of this request's cached answer, if it was damaged ("" if it was not)."""
        if key in self.dropped:
            return "; its cached answer was unreadable and was removed"
        if self.recovered_from is not None:
            return f"; the cache file was unreadable and was moved to {self.recovered_from}"
        return ""

    def put(self, key: str, answer: dict) -> None:
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO answers VALUES (?, ?, ?)",
                             (key, json.dumps(answer, separators=(",", ":")), time.time()))

    def __len__(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM answers").fetchone()[0]

    def close(self) -> None:
        self._db.close()
