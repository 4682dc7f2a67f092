"""Concept vectors and their cosine distances, computed once per source and cached on disk.

The cache key is the source file's SHA-256 and the list of concepts, so a different file or
another concept list never reads a stale matrix. Files are written to a temporary name and
renamed, so an interrupted run leaves no half-written cache entry.
"""

from __future__ import annotations

import hashlib
import logging
import os
import re
import tempfile
import zipfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.knowledge.vectors import WordVectors, cosine_distances

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class ConceptVectors:
    """Vectors of a list of concepts (NaN rows for those without one) and their distances."""

    label: str
    concepts: tuple[str, ...]
    vectors: np.ndarray
    distances: np.ndarray
    missing: tuple[str, ...]

    def expand(self, concept_of_item: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        """Per-item vectors and item x item distances, from each item's concept."""
        index = {c: i for i, c in enumerate(self.concepts)}
        rows = np.array([index[c] for c in concept_of_item], dtype=int)
        return self.vectors[rows], self.distances[np.ix_(rows, rows)]


def compute(source: WordVectors, concepts: Sequence[str]) -> ConceptVectors:
    vectors, missing = source.concept_matrix(concepts)
    return ConceptVectors(source.label, tuple(concepts), vectors, cosine_distances(vectors), missing)


def cache_key(checksum: str, label: str, concepts: Sequence[str]) -> str:
    text = "\n".join([checksum, label, *concepts])
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def cached(cache_dir: Path, checksum: str, label: str, concepts: Sequence[str],
           load_source: Callable[[], WordVectors]) -> ConceptVectors:
    """The concepts' vectors and distances from the cache, else computed from
    ``load_source()`` and stored."""
    concepts = tuple(concepts)
    key = cache_key(checksum, label, concepts)
    safe = re.sub(r"[^A-Za-z0-9.-]+", "_", label).strip("_")
    path = Path(cache_dir) / f"{safe}-{key[:24]}.npz"
    if path.is_file():
        found = _read(path, label, concepts)
        if found is not None:
            log.info("vectors for %d concepts from cache %s", len(concepts), path)
            return found
    result = compute(load_source(), concepts)
    _save(path, result)
    return result


def _read(path: Path, label: str, concepts: tuple[str, ...]) -> ConceptVectors | None:
    """The cache entry at ``path`` if it is for these concepts; an unreadable entry is named,
    moved aside (``.corrupt``) and None returned, so it is computed again (other entries stay)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            if tuple(data["concepts"]) != concepts or str(data["label"]) != label:
                return None
            n = len(concepts)
            cv = ConceptVectors(label, concepts, data["vectors"], data["distances"],
                                tuple(str(m) for m in data["missing"]))
        if cv.vectors.shape[0] != n or cv.distances.shape != (n, n):
            raise ValueError(f"arrays of shape {cv.vectors.shape} and {cv.distances.shape} for {n} concepts")
        return cv
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        aside = path.with_name(path.name + ".corrupt")
        os.replace(path, aside)
        log.warning("vector cache entry %s is unreadable (%s); moved it to %s and computing it again",
                    path, exc or type(exc).__name__, aside)
        return None


def _save(path: Path, cv: ConceptVectors) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, label=np.array(cv.label), concepts=np.array(cv.concepts, dtype=str),
                     vectors=cv.vectors, distances=cv.distances, missing=np.array(cv.missing, dtype=str))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    log.info("cached vectors for %d concepts in %s", len(cv.concepts), path)
