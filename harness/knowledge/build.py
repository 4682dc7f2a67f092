"""Build the :class:`~harness.construal.Knowledge` of one map from a configuration.

``build_knowledge(world, map_name, config)``:

1. each item's concept: the authors' ``id_uri`` (default) or its Malmo type normalised and
   trimmed until the vector source knows it (``knowledge.concepts: normalised``);
2. the direct retrieval levels: the authors' cached table (default) or built from the
   relation store (``knowledge.levels: store``);
3. the item vectors and item x item cosine distances from the chosen source, cached on disk
   by source checksum and concept list; items without a vector are logged by name.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from pathlib import Path

from harness.config import Config, KnowledgeConfig
from harness.construal import Beliefs, Knowledge
from harness.knowledge import authors, distances
from harness.knowledge.distances import ConceptVectors
from harness.knowledge.uri import known_concept
from harness.knowledge.vectors import (
    GLOVE_LABEL, MINI_H5_LABEL, VectorSourceError, WordVectors, combined_checksum, glove_files, load_glove,
    load_mini_h5, load_numberbatch_text, needed_terms, text_label)
from clt_world import World
from clt_world.files import sha256_of

log = logging.getLogger(__name__)


def assemble(items: Sequence[str], locations: Sequence[str], concept_of_item: Sequence[str],
             concept_vectors: ConceptVectors, direct_levels: Mapping[int, Beliefs]) -> Knowledge:
    """A :class:`Knowledge` from per-item concepts, their vectors and the direct levels."""
    vectors, dist = concept_vectors.expand(concept_of_item)
    missing_concepts = set(concept_vectors.missing)
    missing = tuple(item for item, c in zip(items, concept_of_item) if c in missing_concepts)
    if missing:
        log.info("%d item(s) have no vector in %s and take no part in similarity or clustering: %s",
                    len(missing), concept_vectors.label, ", ".join(missing))
    return Knowledge(items=tuple(items), locations=tuple(locations), direct_levels=direct_levels,
                     distances=dist, vectors=vectors, vector_source=concept_vectors.label,
                     missing_vectors=missing)


# --------------------------------------------------------------------------- vector sources

def source_identity(cfg: KnowledgeConfig) -> tuple[str, str]:
    """``(label, checksum)`` of the configured vector source, without loading it."""
    if cfg.vectors == "glove":
        return GLOVE_LABEL, combined_checksum(glove_files())
    path = _numberbatch_path(cfg)
    return (MINI_H5_LABEL if path.suffix == ".h5" else text_label(path)), sha256_of(path)


def _numberbatch_path(cfg: KnowledgeConfig) -> Path:
    if cfg.vectors_path is None:
        raise VectorSourceError("knowledge.vectors is numberbatch but knowledge.vectors_path is not set "
                                "(clt data fetch numberbatch downloads numberbatch-en-19.08.txt.gz)")
    if not cfg.vectors_path.is_file():
        raise VectorSourceError(f"{cfg.vectors_path}: no such vector file (knowledge.vectors_path)")
    return cfg.vectors_path


def load_source(cfg: KnowledgeConfig, concepts: Sequence[str] | None = None) -> WordVectors:
    """The configured vector source; only the terms ``concepts`` need when given."""
    if cfg.vectors == "glove":
        return load_glove()
    path = _numberbatch_path(cfg)
    wanted = None if concepts is None else needed_terms(concepts, "numberbatch")
    if path.suffix == ".h5":
        return load_mini_h5(path, wanted)
    return load_numberbatch_text(path, wanted)


def item_concepts(world: World, cfg: Config, source: WordVectors | None = None) -> list[str]:
    """Each item's ConceptNet concept, in item order."""
    items = world.items.items_in_order
    if cfg.knowledge.concepts == "authors":
        table = authors.load_table(cfg.clt_dir, cfg.data.verify_checksums)
        return [table.concept(it.name) for it in items]
    source = source or load_source(cfg.knowledge)
    known = source.known_uris()
    out = []
    for it in items:
        uri = known_concept(it.malmo_type, known, cfg.knowledge.uri_fallback)
        out.append(uri if uri is not None else known_concept(it.name, known, cfg.knowledge.uri_fallback)
                   or "/c/en/" + it.malmo_type)
    return out


def concept_vectors(cfg: KnowledgeConfig, concepts: Sequence[str]) -> ConceptVectors:
    """Vectors and distances of the distinct concepts, from the disk cache when it has them."""
    unique = sorted(set(concepts))
    label, checksum = source_identity(cfg)
    return distances.cached(cfg.vectors_cache, checksum, label, unique, lambda: load_source(cfg, unique))


def build_knowledge(world: World, map_name: str, cfg: Config) -> Knowledge:
    """Everything the construal methods know about ``map_name`` under ``cfg``."""
    from harness.knowledge.levels import direct_levels

    concepts = item_concepts(world, cfg)
    levels = direct_levels(world, map_name, cfg, concepts)
    locations = tuple(loc.name for loc in world.town.locations(map_name))
    names = tuple(world.items)
    return assemble(names, locations, concepts, concept_vectors(cfg.knowledge, concepts), levels)
