"""Direct retrieval levels: where ConceptNet puts an item, directly and through RelatedTo hops.

A directed networkx graph holds concept nodes, ``related`` edges between concepts (both ways
round for a symmetric RelatedTo) and ``at`` edges from a concept to a location label. For an
item's concept c, a map location is at level h when the nearest concept with an ``at`` edge
to it lies h RelatedTo hops from c (h = 0: c's own AtLocation edges). As in the authors'
``conceptnet.xlsx``, level h lists only the locations first reached at hop h.

Location labels are matched after dropping one leading determiner ("a lake", "your house"),
as the authors' ``remove_determiner`` did, and lower-casing.

Built from a relation store, the levels equal the authors' table on what the store holds, but a
store filled from today's API or dump will not reproduce ``conceptnet.xlsx`` row for row: the
authors read only the first page of each query (50 edges), identified a RelatedTo neighbour by
its label trimmed to a concept their Numberbatch knew (``get_uri``) where this reads the edge's
node, and ConceptNet itself has changed since. ``knowledge.levels: authors`` is their table.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence
from typing import Protocol

import networkx as nx

from clt_world import World
from harness.config import Config
from harness.construal import Beliefs

log = logging.getLogger(__name__)

DETERMINERS = frozenset(("a", "an", "the", "this", "that", "these", "those",
                         "my", "your", "his", "her", "its", "our", "their"))


class RelationSource(Protocol):
    """Where edges come from: the relation store, or the API through its cache."""

    def location_labels(self, concept: str) -> Iterable[str]: ...

    def related(self, concept: str, symmetric: bool = True) -> Iterable[str]: ...


def location_label(text: str) -> str:
    """``"The Post Office"`` -> ``"post office"``: lower case, one leading determiner dropped."""
    words = text.strip().lower().split(" ")
    if len(words) > 1 and words[0] in DETERMINERS:
        words = words[1:]
    return " ".join(words)


class RetrievalGraph:
    """The part of ConceptNet reachable from the items' concepts, grown on demand."""

    def __init__(self, source: RelationSource, symmetric: bool = True):
        self.source = source
        self.symmetric = symmetric
        self.graph = nx.DiGraph()
        self._located: set[str] = set()
        self._expanded: set[str] = set()

    def _add_locations(self, concept: str) -> None:
        if concept not in self._located:
            self._located.add(concept)
            self.graph.add_node(concept, kind="concept")
            for label in self.source.location_labels(concept):
                loc = ("location", location_label(label))
                self.graph.add_node(loc, kind="location")
                self.graph.add_edge(concept, loc, rel="at")

    def _add_related(self, concept: str) -> None:
        if concept not in self._expanded:
            self._expanded.add(concept)
            for other in self.source.related(concept, self.symmetric):
                self.graph.add_edge(concept, other, rel="related")
                if self.symmetric:
                    self.graph.add_edge(other, concept, rel="related")

    def grow(self, concept: str, max_hops: int) -> None:
        """Fetch what ``max_hops`` hops from ``concept`` need: RelatedTo edges of the concepts
        fewer than ``max_hops`` hops away, AtLocation edges of all within reach."""
        frontier = [concept]
        seen = {concept}
        for hop in range(max_hops + 1):
            for c in frontier:
                self._add_locations(c)
                if hop < max_hops:
                    self._add_related(c)
            frontier = [n for c in frontier if hop < max_hops for n in self._related_of(c) if n not in seen]
            seen.update(frontier)

    def _related_of(self, concept: str) -> list[str]:
        return [n for n, data in self.graph[concept].items() if data["rel"] == "related"]

    def first_hops(self, concept: str, max_hops: int) -> dict[str, int]:
        """location label -> the fewest RelatedTo hops at which ``concept`` reaches it."""
        self.grow(concept, max_hops)
        related = nx.subgraph_view(self.graph, filter_edge=lambda u, v: self.graph[u][v]["rel"] == "related")
        hops = nx.single_source_shortest_path_length(related, concept, cutoff=max_hops)
        out: dict[str, int] = {}
        for node, h in sorted(hops.items(), key=lambda kv: kv[1]):
            for target, data in self.graph[node].items():
                if data["rel"] == "at":
                    out.setdefault(target[1], h)
        return out


def levels_from_source(source: RelationSource, items: Sequence[str], concepts: Sequence[str],
                       locations: Sequence[str], max_hops: int, symmetric: bool = True) -> dict[int, Beliefs]:
    """hop -> per item, the map locations first reached at that hop."""
    graph = RetrievalGraph(source, symmetric)
    on_map = set(locations)
    per_hop: list[dict[str, list[str]]] = [{} for _ in range(max_hops + 1)]
    by_concept: dict[str, dict[str, int]] = {}
    for item, concept in zip(items, concepts):
        if concept not in by_concept:
            by_concept[concept] = graph.first_hops(concept, max_hops)
        for loc, h in by_concept[concept].items():
            if loc in on_map:
                per_hop[h].setdefault(item, []).append(loc)
    log.info("direct retrieval levels from %d concepts (%d graph nodes)", len(by_concept),
             graph.graph.number_of_nodes())
    return {h: Beliefs.from_dict(items, locations, per_hop[h]) for h in range(max_hops + 1)}


def relation_source(cfg: Config) -> RelationSource:
    """The relation store filled from ``knowledge.dump`` when given, else the API through its cache."""
    from harness.knowledge.conceptnet_api import ApiRelations, ConceptNetClient
    from harness.knowledge.dump import import_dump
    from harness.knowledge.store import RelationStore

    # one store per source, beside the API cache, so edges of one source never mix with another's
    cache = cfg.knowledge.cache
    if cfg.knowledge.dump is not None:
        store = RelationStore(cache.with_name(f"relations-{cfg.knowledge.dump.name}.sqlite"))
        import_dump(cfg.knowledge.dump, store)
        return store
    return ApiRelations(ConceptNetClient.from_config(cfg.knowledge), RelationStore(cache.with_name("relations-api.sqlite")))


def direct_levels(world: World, map_name: str, cfg: Config, concepts: Sequence[str]) -> dict[int, Beliefs]:
    """The configured direct retrieval levels of ``map_name`` (``knowledge.levels``)."""
    from harness.knowledge.authors import authors_levels, load_table

    items = tuple(world.items)
    locations = tuple(loc.name for loc in world.town.locations(map_name))
    if cfg.knowledge.levels == "authors":
        return authors_levels(load_table(cfg.clt_dir, cfg.data.verify_checksums), items, locations, map_name)
    return levels_from_source(relation_source(cfg), items, concepts, locations,
                              max(cfg.construal.direct_hops), cfg.knowledge.related_to == "symmetric")
