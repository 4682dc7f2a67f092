"""A corrupted cache is named, set aside and rebuilt, and never costs the rest of the cache.

The ConceptNet answer cache and the relation store are SQLite files; the vector cache is one
``.npz`` per source and concept list. Each is damaged on disk here as a crash or a full disk
would, then used by the real code (a loopback HTTP server stands in for ConceptNet).
"""

from __future__ import annotations

import logging
import sqlite3

import numpy as np
import pytest

from harness.knowledge import distances
from harness.knowledge.answer_cache import AnswerCache
from harness.knowledge.conceptnet_api import ConceptNetClient, OfflineMiss
from harness.knowledge.store import Edge, RelationStore
from harness.knowledge.vectors import load_numberbatch_text
from loopback import Loopback, Reply
from synthetic_vectors import write_word2vec

PAGE = "/query?limit=1000&rel=/r/AtLocation&start=/c/en/boat"
ANSWER = {"@id": PAGE, "edges": []}


def test_an_answer_cache_that_is_not_a_database_is_moved_aside_and_rebuilt(tmp_path, caplog):
    path = tmp_path / "conceptnet.sqlite"
    path.write_bytes(b"this is not an SQLite file, it was overwritten\n" * 20)
    with Loopback({PAGE: Reply.json(ANSWER)}) as server:
        with caplog.at_level(logging.WARNING):
            cache = AnswerCache(path)
        client = ConceptNetClient(server.url, cache)
        assert client.query(start="/c/en/boat", rel="/r/AtLocation") == []
        assert client.requests_made == 1
    aside = tmp_path / "conceptnet.sqlite.corrupt"
    assert aside.read_bytes().startswith(b"this is not an SQLite file")     # kept, not deleted
    assert f"the ConceptNet answer cache {path} is not a readable SQLite database" in caplog.text
    assert str(aside) in caplog.text
    assert len(AnswerCache(path)) == 1                                     # the new cache holds the answer


def test_offline_with_a_corrupted_cache_says_so(tmp_path):
    path = tmp_path / "conceptnet.sqlite"
    path.write_bytes(b"\0garbage" * 100)
    client = ConceptNetClient("http://127.0.0.1:1", AnswerCache(path), offline=True)
    with pytest.raises(OfflineMiss) as err:
        client.query(start="/c/en/boat", rel="/r/AtLocation")
    assert f"the cache file was unreadable and was moved to {path}.corrupt" in str(err.value)


def test_one_unreadable_answer_is_dropped_and_the_rest_of_the_cache_stays(tmp_path):
    path = tmp_path / "conceptnet.sqlite"
    cache = AnswerCache(path)
    cache.put("http://x/query?a=1", {"edges": [1]})
    cache.put("http://x/query?a=2", {"edges": [2]})
    cache.close()
    with sqlite3.connect(path) as db:                                       # one body half-written
        db.execute("UPDATE answers SET body = '{\"edges\": [' WHERE request = 'http://x/query?a=1'")
    cache = AnswerCache(path)
    assert cache.get("http://x/query?a=1") is None
    assert cache.get("http://x/query?a=2") == {"edges": [2]}
    assert len(cache) == 1 and not (tmp_path / "conceptnet.sqlite.corrupt").exists()
    assert "its cached answer was unreadable and was removed" in cache.damage("http://x/query?a=1")


def test_a_corrupted_relation_store_is_moved_aside_and_a_second_one_gets_the_next_name(tmp_path):
    path = tmp_path / "relations-api.sqlite"
    for n in (1, 2):
        path.write_bytes(f"broken {n}".encode() * 50)
        store = RelationStore(path)
        assert store.recovered_from == tmp_path / ("relations-api.sqlite.corrupt" + ("" if n == 1 else "-2"))
        assert store.add([Edge.english("/r/AtLocation", "/c/en/boat", "/c/en/lake")]) == 1
        store.close()
    assert (tmp_path / "relations-api.sqlite.corrupt").read_bytes().startswith(b"broken 1")
    assert (tmp_path / "relations-api.sqlite.corrupt-2").read_bytes().startswith(b"broken 2")


def test_a_truncated_vector_cache_entry_is_recomputed_and_other_entries_stay(tmp_path, caplog):
    vectors = {"boat": np.array([1.0, 0.0]), "lake": np.array([1.0, 1.0]), "cake": np.array([0.0, 1.0])}
    source = load_numberbatch_text(write_word2vec(tmp_path / "v.txt.gz", vectors))
    loads = []

    def load():
        loads.append(1)
        return source

    cache = tmp_path / "cache"
    a, b = ["/c/en/boat", "/c/en/lake"], ["/c/en/cake", "/c/en/lake"]
    first_a = distances.cached(cache, source.checksum, source.label, a, load)
    distances.cached(cache, source.checksum, source.label, b, load)
    entry_a, entry_b = sorted(cache.glob("*.npz"), key=lambda p: p.stat().st_mtime_ns)
    entry_a.write_bytes(entry_a.read_bytes()[:100])                       # a crash mid-write elsewhere
    b_bytes = entry_b.read_bytes()
    with caplog.at_level(logging.WARNING):
        again = distances.cached(cache, source.checksum, source.label, a, load)
    assert len(loads) == 3                                                 # a computed again, once
    np.testing.assert_array_equal(again.distances, first_a.distances)
    assert f"vector cache entry {entry_a} is unreadable" in caplog.text
    assert entry_a.with_name(entry_a.name + ".corrupt").is_file() and entry_a.is_file()
    assert entry_b.read_bytes() == b_bytes
    distances.cached(cache, source.checksum, source.label, b, load)
    assert len(loads) == 3                                                 # b still from the cache
