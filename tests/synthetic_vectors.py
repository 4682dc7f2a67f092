"""Word vectors made to order: a Gram matrix with chosen cosine distances, written as a
Numberbatch-style word2vec ``.txt.gz`` so tests read them through the real loader."""

from __future__ import annotations

import gzip
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from harness.construal import Beliefs, Knowledge
from harness.knowledge import distances
from harness.knowledge.build import assemble
from harness.knowledge.vectors import WordVectors, load_numberbatch_text


def gram_vectors(names: Sequence[str], distance: Mapping[tuple[str, str], float], dim: int = 6,
                 seed: int = 0) -> dict[str, np.ndarray]:
    """Vectors whose pairwise cosine distances are exactly ``distance`` (unlisted pairs: 0.9),
    rotated at random and given random lengths, so only their angles carry the distances."""
    n = len(names)
    gram = np.eye(n)
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            if i != j:
                d = distance.get((a, b), distance.get((b, a), 0.9))
                gram[i, j] = 1.0 - d
    lower = np.linalg.cholesky(gram)            # rows: unit vectors with that Gram matrix
    rng = np.random.default_rng(seed)
    rotation, _ = np.linalg.qr(rng.normal(size=(dim, dim)))
    padded = np.zeros((n, dim))
    padded[:, :n] = lower
    scaled = (padded @ rotation) * rng.uniform(0.5, 3.0, size=(n, 1))
    return dict(zip(names, scaled))


def write_word2vec(path: Path, vectors: Mapping[str, np.ndarray]) -> Path:
    dim = len(next(iter(vectors.values())))
    with gzip.open(path, "wt", encoding="utf-8") as fh:
        fh.write(f"{len(vectors)} {dim}\n")
        for term, v in vectors.items():
            fh.write(term + " " + " ".join(f"{x:.9g}" for x in v) + "\n")
    return path


def numberbatch_file(tmp_path: Path, names: Sequence[str], distance: Mapping[tuple[str, str], float],
                     **kw) -> WordVectors:
    """Gram vectors of ``names`` through a word2vec file and the Numberbatch text loader."""
    path = write_word2vec(tmp_path / "numberbatch-test.txt.gz", gram_vectors(names, distance, **kw))
    return load_numberbatch_text(path)


def knowledge_of(source: WordVectors, items: Sequence[str], locations: Sequence[str],
                 concepts: Sequence[str] | None = None,
                 levels: Mapping[int, Beliefs] | None = None) -> Knowledge:
    """A Knowledge built by the real code path: concepts -> vectors -> distances -> items."""
    concepts = list(concepts or ["/c/en/" + it.replace(" ", "_") for it in items])
    cv = distances.compute(source, sorted(set(concepts)))
    empty = Beliefs.empty(items, locations)
    return assemble(items, locations, concepts, cv, levels or {0: empty, 1: empty, 2: empty})
