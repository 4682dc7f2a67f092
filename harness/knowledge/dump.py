"""Read the ConceptNet assertion dump into the relation store, streamed.

``conceptnet-assertions-5.7.0.csv.gz`` is tab-separated despite its name: edge URI, relation,
start, end, then a JSON object (weight, sources, dataset, license, surfaceText...). It holds
about 34 million assertions, so it is read line by line and never loaded whole; only English
``AtLocation`` and ``RelatedTo`` edges are kept.
"""

from __future__ import annotations

import gzip
import json
import logging
from collections.abc import Iterator
from itertools import islice
from pathlib import Path

from clt_world.files import sha256_of
from harness.knowledge.store import RELATIONS, Edge, RelationStore

log = logging.getLogger(__name__)
BATCH = 10_000


class DumpError(RuntimeError):
    """The dump is unreadable or a line is not in the assertion format."""


def read_dump(path: Path) -> Iterator[Edge]:
    """The kept edges of a (gzip) assertion dump, in file order."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    try:
        with opener(path, "rt", encoding="utf-8") as fh:
            for n, line in enumerate(fh, 1):
                fields = line.rstrip("\n").split("\t")
                if len(fields) != 5:
                    raise DumpError(f"{path}:{n}: {len(fields)} tab-separated fields, expected 5")
                _, rel, start, end, info = fields
                if rel not in RELATIONS or not (start.startswith("/c/en/") and end.startswith("/c/en/")):
                    continue
                try:
                    weight = float(json.loads(info).get("weight", 1.0))
                except (ValueError, AttributeError):
                    raise DumpError(f"{path}:{n}: the fifth field is not a JSON object") from None
                edge = Edge.english(rel, start, end, weight=weight)
                if edge is not None:
                    yield edge
    except (OSError, EOFError, UnicodeDecodeError) as exc:
        raise DumpError(f"{path}: cannot read the assertion dump ({exc})") from None


def import_dump(path: Path, store: RelationStore) -> int:
    """Add the dump's kept edges to ``store`` once (a second call with the same file does nothing)."""
    path = Path(path)
    checksum = sha256_of(path)
    if store.imported(str(path.resolve()), checksum):
        log.info("%s: already in the relation store %s", path, store.path)
        return 0
    edges = read_dump(path)
    added = 0
    while batch := list(islice(edges, BATCH)):
        added += store.add(batch)
    store.record_import(str(path.resolve()), checksum, added)
    log.info("%s: %d English AtLocation/RelatedTo edges added to %s", path, added, store.path)
    return added
