"""The relation store: English ``AtLocation`` and ``RelatedTo`` edges in SQLite.

Filled from the ConceptNet assertion dump (:mod:`.dump`) or from API answers
(:class:`harness.knowledge.conceptnet_api.ApiRelations`); read by the direct retrieval
levels (:mod:`.levels`). Concepts are stored without senses (``/c/en/dog``, not
``/c/en/dog/n``); ``end_label`` keeps the text the location matching reads.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from harness.knowledge.sqlite_file import open_cache
from harness.knowledge.uri import label_of, language_of, strip_sense

AT_LOCATION = "/r/AtLocation"
RELATED_TO = "/r/RelatedTo"
RELATIONS = (AT_LOCATION, RELATED_TO)

_SCHEMA = """
CREATE TABLE IF NOT EXISTS edges (
    rel TEXT NOT NULL, start TEXT NOT NULL, "end" TEXT NOT NULL, end_label TEXT NOT NULL,
    weight REAL NOT NULL, PRIMARY KEY (rel, start, "end"));
CREATE INDEX IF NOT EXISTS edges_by_end ON edges (rel, "end");
CREATE TABLE IF NOT EXISTS imports (source TEXT PRIMARY KEY, checksum TEXT NOT NULL, edges INTEGER NOT NULL);
"""


@dataclass(frozen=True)
class Edge:
    """One assertion between two English concepts (senses stripped)."""

    rel: str
    start: str
    end: str
    end_label: str
    weight: float = 1.0

    @classmethod
    def english(cls, rel: str, start: str, end: str, end_label: str | None = None,
                weight: float = 1.0) -> Edge | None:
        """The edge if it is a kept relation between two English concepts, else None."""
        if rel not in RELATIONS or language_of(start) != "en" or language_of(end) != "en":
            return None
        end = strip_sense(end)
        return cls(rel, strip_sense(start), end, end_label or label_of(end), float(weight))


class RelationStore:
    """SQLite-backed edges; the same file may also hold the API cache."""

    def __init__(self, path: Path | str):
        self.path = Path(path)
        if str(path) != ":memory:":
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self._db, self.recovered_from = open_cache(path, _SCHEMA, "the relation store")

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> RelationStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def add(self, edges: Iterable[Edge]) -> int:
        """Store edges (an edge already there is kept); the number of new ones."""
        before = self.count()
        with self._db:
            self._db.executemany(
                'INSERT OR IGNORE INTO edges (rel, start, "end", end_label, weight) VALUES (?, ?, ?, ?, ?)',
                ((e.rel, e.start, e.end, e.end_label, e.weight) for e in edges))
        return self.count() - before

    def count(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM edges").fetchone()[0]

    def location_labels(self, concept: str) -> list[str]:
        """End labels of the AtLocation edges that start at ``concept``."""
        rows = self._db.execute('SELECT end_label FROM edges WHERE rel = ? AND start = ? ORDER BY rowid',
                                (AT_LOCATION, concept))
        return [r[0] for r in rows]

    def related(self, concept: str, symmetric: bool = True) -> list[str]:
        """RelatedTo neighbours: ends of edges from ``concept``, and starts of edges to it when
        ``symmetric`` (RelatedTo is symmetric but stored either way round)."""
        out = [r[0] for r in self._db.execute(
            'SELECT "end" FROM edges WHERE rel = ? AND start = ? ORDER BY rowid', (RELATED_TO, concept))]
        if symmetric:
            out += [r[0] for r in self._db.execute(
                'SELECT start FROM edges WHERE rel = ? AND "end" = ? ORDER BY rowid', (RELATED_TO, concept))]
        return list(dict.fromkeys(c for c in out if c != concept))

    def imported(self, source: str, checksum: str) -> bool:
        row = self._db.execute("SELECT checksum FROM imports WHERE source = ?", (source,)).fetchone()
        return row is not None and row[0] == checksum

    def record_import(self, source: str, checksum: str, edges: int) -> None:
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO imports VALUES (?, ?, ?)", (source, checksum, edges))
