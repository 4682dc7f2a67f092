"""The ConceptNet /query client against a real loopback HTTP server (no mocked requests)."""

from __future__ import annotations

import pytest

from harness.config import Config, with_overrides
from harness.knowledge.answer_cache import AnswerCache, request_key
from harness.knowledge.conceptnet_api import (ApiRelations, ConceptNetClient, ConceptNetError, OfflineMiss,
                                              TransientError, retry_after_seconds)
from harness.knowledge.ratelimit import RateLimiter
from harness.knowledge.store import RelationStore
from loopback import Loopback, Reply


def node(uri, label=None, language="en"):
    term = uri.split("/")[3]
    return {"@id": uri, "label": label or term.replace("_", " "), "language": language, "term": "/".join(uri.split("/")[:4])}


def edge(rel, start, end, end_label=None, weight=1.0):
    return {"@id": f"/a/[/r/{rel}/,{start}/,{end}/]", "rel": {"@id": f"/r/{rel}", "label": rel},
            "start": node(start), "end": node(end, end_label, end.split("/")[2]), "weight": weight,
            "surfaceText": None, "dataset": "/d/conceptnet/4/en", "license": "cc:by/4.0",
            "sources": [{"@id": "/s/contributor/omcs/test"}]}


RELATED_1 = "/query?node=/c/en/boat&rel=/r/RelatedTo&other=/c/en&limit=2"
RELATED_2 = "/query?node=/c/en/boat&rel=/r/RelatedTo&other=/c/en&offset=2&limit=2"
LOCATED = "/query?start=/c/en/boat&rel=/r/AtLocation&limit=2"
PAGES = {
    RELATED_1: Reply.json({"@id": RELATED_1, "edges": [
        edge("RelatedTo", "/c/en/boat/n", "/c/en/sail"),            # sense on our end
        edge("RelatedTo", "/c/en/ship", "/c/en/boat")],              # stored the other way round
        "view": {"@id": RELATED_1, "firstPage": RELATED_1, "nextPage": RELATED_2}}),
    RELATED_2: Reply.json({"@id": RELATED_2, "edges": [edge("RelatedTo", "/c/en/boat", "/c/en/oar/n/wn")],
                           "view": {"@id": RELATED_2, "firstPage": RELATED_1, "previousPage": RELATED_1}}),
    LOCATED: Reply.json({"@id": LOCATED, "edges": [edge("AtLocation", "/c/en/boat", "/c/en/lake", "a lake"),
                                                   edge("AtLocation", "/c/en/boat", "/c/fr/lac")]}),
}
BODY = PAGES[LOCATED].body


class Sleeps(list):
    """An injected sleep: records what it was asked to wait, waits nothing."""

    def __call__(self, seconds: float) -> None:
        self.append(seconds)


def client(server, tmp_path, sleep=None, **kw):
    kw.setdefault("page_limit", 2)
    return ConceptNetClient(server.url, AnswerCache(tmp_path / "cache.sqlite"), sleep=sleep if sleep is not None else Sleeps(), **kw)


def test_pages_followed_edges_read_and_second_run_asks_nothing(tmp_path):
    with Loopback(PAGES) as server:
        first = client(server, tmp_path)
        store = RelationStore(tmp_path / "cache.sqlite")
        relations = ApiRelations(first, store)
        assert relations.related("/c/en/boat") == ["/c/en/sail", "/c/en/ship", "/c/en/oar"]
        assert relations.location_labels("/c/en/boat") == ["a lake"]           # French end dropped
        assert first.requests_made == 3 and len(server.requests) == 3
        assert server.requests[0][1]["Accept"] == "application/json"
        assert store.count() == 4 and store.related("/c/en/boat") == ["/c/en/sail", "/c/en/oar", "/c/en/ship"]

        second = client(server, tmp_path)
        assert ApiRelations(second).related("/c/en/boat") == ["/c/en/sail", "/c/en/ship", "/c/en/oar"]
        assert second.requests_made == 0 and len(server.requests) == 3          # all from the cache


def test_outgoing_relatedto_queries_start(tmp_path):
    outgoing = "/query?start=/c/en/boat&rel=/r/RelatedTo&other=/c/en&limit=2"
    page = Reply.json({"edges": [edge("RelatedTo", "/c/en/boat", "/c/en/sail")]})
    with Loopback({outgoing: page}) as server:
        assert ApiRelations(client(server, tmp_path)).related("/c/en/boat", symmetric=False) == ["/c/en/sail"]


def test_429_retry_after_is_honoured(tmp_path):
    sleeps = Sleeps()
    with Loopback(PAGES, faults=[Reply(429, b"slow down", {"Retry-After": "7"})]) as server:
        c = client(server, tmp_path, sleep=sleeps, backoff_s=0.5)
        assert len(c.query(start="/c/en/boat", rel="/r/AtLocation")) == 2
    assert c.requests_made == 2 and sleeps == [7.0]


def test_5xx_retried_with_exponential_backoff(tmp_path):
    sleeps = Sleeps()
    faults = [Reply(500, b"oops"), Reply(502, b"bad gateway"), Reply(503, b"")]
    with Loopback(PAGES, faults=faults) as server:
        c = client(server, tmp_path, sleep=sleeps, backoff_s=1.0)
        assert len(c.query(start="/c/en/boat", rel="/r/AtLocation")) == 2
    assert c.requests_made == 4
    assert sleeps == [1.0, 2.0, 4.0]


def test_slow_answer_past_the_timeout_is_retried(tmp_path):
    with Loopback(PAGES, faults=[Reply.json({"edges": []}, delay=1.0)]) as server:
        c = client(server, tmp_path, timeout_s=0.2)
        assert len(c.query(start="/c/en/boat", rel="/r/AtLocation")) == 2   # not the slow empty answer
    assert c.requests_made == 2


@pytest.mark.parametrize("fault", [
    Reply(200, BODY, {"Content-Type": "application/json"}, send_bytes=len(BODY) // 2),  # connection cut
    Reply(200, BODY[: len(BODY) // 2], {"Content-Type": "application/json"}),            # JSON cut short
])
def test_truncated_bodies_are_retried(tmp_path, fault):
    with Loopback(PAGES, faults=[fault]) as server:
        c = client(server, tmp_path)
        assert len(c.query(start="/c/en/boat", rel="/r/AtLocation")) == 2
    assert c.requests_made == 2
    assert len(AnswerCache(tmp_path / "cache.sqlite")) == 1                    # only the whole answer


def test_gives_up_after_max_attempts_and_caches_nothing(tmp_path):
    with Loopback(PAGES, faults=[Reply(500, b"down")] * 10) as server:
        c = client(server, tmp_path, max_attempts=3)
        with pytest.raises(TransientError, match="HTTP 500"):
            c.query(start="/c/en/boat", rel="/r/AtLocation")
    assert c.requests_made == 3 and len(AnswerCache(tmp_path / "cache.sqlite")) == 0


def test_client_errors_are_not_retried(tmp_path):
    with Loopback({}) as server:
        c = client(server, tmp_path)
        with pytest.raises(ConceptNetError, match="HTTP 404"):
            c.query(start="/c/en/nothing", rel="/r/AtLocation")
    assert c.requests_made == 1


def test_connection_refused_is_retried_then_reported(tmp_path):
    with Loopback({}) as server:
        url = server.url
    c = ConceptNetClient(url, AnswerCache(tmp_path / "c.sqlite"), sleep=Sleeps(), max_attempts=2)
    with pytest.raises(TransientError, match="ConnectionError"):
        c.query(start="/c/en/boat")
    assert c.requests_made == 2


def test_offline_answers_from_the_cache_only(tmp_path):
    with Loopback(PAGES) as server:
        offline = client(server, tmp_path, offline=True)
        with pytest.raises(OfflineMiss, match=r"no answer for GET http://127\.0\.0\.1:\d+/query\?limit=2&rel=/r/"
                                              r"AtLocation&start=/c/en/boat"):
            offline.query(start="/c/en/boat", rel="/r/AtLocation")
        assert server.requests == []
        client(server, tmp_path).query(start="/c/en/boat", rel="/r/AtLocation")
        assert len(offline.query(start="/c/en/boat", rel="/r/AtLocation")) == 2
        assert offline.requests_made == 0 and len(server.requests) == 1


def test_request_keys_are_normalised():
    assert request_key("/query?rel=/r/AtLocation&start=/c/en/boat") \
        == request_key("/query", {"start": "/c/en/boat", "rel": "/r/AtLocation"}) \
        == "/query?rel=/r/AtLocation&start=/c/en/boat"


def test_rate_limit_per_minute_and_hour_with_an_injected_clock():
    now = [0.0]
    sleeps = Sleeps()

    def sleep(seconds):
        sleeps.append(seconds)
        now[0] += seconds

    limiter = RateLimiter.per_minute_and_hour(2, 3, clock=lambda: now[0], sleep=sleep)
    for _ in range(3):
        limiter.acquire()
    assert sleeps == [60.0]                     # the third call waits for the minute window
    limiter.acquire()                           # the fourth: the hour allows 3
    assert now[0] == pytest.approx(3600.0)


def test_rate_limit_applies_to_real_requests(tmp_path):
    now = [0.0]
    sleeps = Sleeps()

    def sleep(seconds):
        sleeps.append(seconds)
        now[0] += seconds

    with Loopback(PAGES) as server:
        limiter = RateLimiter(((1, 10.0),), clock=lambda: now[0], sleep=sleep)
        c = client(server, tmp_path, limiter=limiter)
        ApiRelations(c).related("/c/en/boat")
    assert c.requests_made == 2 and sleeps == [10.0]


def test_retry_after_forms():
    assert retry_after_seconds("120") == 120.0
    assert retry_after_seconds(None) is None and retry_after_seconds("soon") is None
    assert retry_after_seconds("Wed, 21 Oct 2015 07:28:00 GMT") == 0.0      # in the past
    assert 3500 < retry_after_seconds(_http_date_in(3600)) <= 3600


def _http_date_in(seconds):
    from email.utils import format_datetime
    from datetime import datetime, timedelta, timezone
    return format_datetime(datetime.now(timezone.utc) + timedelta(seconds=seconds), usegmt=True)


def test_client_from_config(tmp_path):
    cfg = with_overrides(Config(), knowledge={"conceptnet_url": "http://127.0.0.1:1", "cache": tmp_path / "c.db",
                                              "offline": True, "requests_per_minute": 5}).knowledge
    c = ConceptNetClient.from_config(cfg)
    assert c.offline and c.base_url == "http://127.0.0.1:1" and c.limiter.limits == ((5, 60.0), (3600, 3600.0))


def conceptnet_like(edges):
    """A handler answering /query from a list of edges, 'limit' edges a page, with nextPage links."""
    from urllib.parse import parse_qsl, urlencode, urlsplit

    def handle(request) -> Reply:
        parts = urlsplit(request.path)
        q = dict(parse_qsl(parts.query))
        found = [e for e in edges if e.rel == q.get("rel")
                 and (("start" in q and e.start == q["start"])
                      or ("node" in q and q["node"] in (e.start, e.end)))]
        limit, offset = int(q.get("limit", 50)), int(q.get("offset", 0))
        page = found[offset:offset + limit]
        view = {"@id": request.path}
        if offset + limit < len(found):
            view["nextPage"] = "/query?" + urlencode({**q, "offset": offset + limit}, safe="/")
        return Reply.json({"@id": request.path, "view": view, "edges": [
            edge(e.rel.split("/")[-1], e.start, e.end, e.end_label) for e in page]})
    return handle


def test_levels_through_the_api_equal_the_store_and_are_cached(world, tmp_path):
    from hand_made_store import HAND_MADE
    from harness.knowledge.levels import levels_from_source

    items, concepts = ("a boat", "a door"), ["/c/en/boat", "/c/en/door"]
    locations = tuple(loc.name for loc in world.town.locations("high"))
    with RelationStore(tmp_path / "hand.sqlite") as hand:
        hand.add(HAND_MADE)
        expected = levels_from_source(hand, items, concepts, locations, 2)
    with Loopback(handler=conceptnet_like(HAND_MADE)) as server:
        first = client(server, tmp_path)
        mirror = RelationStore(tmp_path / "cache.sqlite")
        assert levels_from_source(ApiRelations(first, mirror), items, concepts, locations, 2) == expected
        assert first.requests_made == len(server.requests) > 10        # pages of 2 edges followed
        assert any("offset=" in p for p in server.paths)
        again = client(server, tmp_path, offline=True)
        assert levels_from_source(ApiRelations(again), items, concepts, locations, 2) == expected
        assert again.requests_made == 0
    # the API's edges were copied into the relation store: it answers alone now
    assert levels_from_source(mirror, items, concepts, locations, 2) == expected
    assert expected[1].locations_of("a boat") and expected[2].locations_of("a door")


def test_another_server_is_another_cache_entry(tmp_path):
    with Loopback(PAGES) as first, Loopback(PAGES) as second:
        client(first, tmp_path).query(start="/c/en/boat", rel="/r/AtLocation")
        client(second, tmp_path).query(start="/c/en/boat", rel="/r/AtLocation")
        assert len(first.requests) == 1 and len(second.requests) == 1


def test_a_next_page_that_repeats_a_page_is_an_error_not_a_loop(tmp_path):
    looping = {LOCATED: Reply.json({"edges": [], "view": {"nextPage": "/query?start=/c/en/boat&rel=/r/AtLocation&limit=2"}})}
    with Loopback(looping) as server:
        with pytest.raises(ConceptNetError, match="pagination does not end"):
            client(server, tmp_path).query(start="/c/en/boat", rel="/r/AtLocation")


def test_waiting_between_retries_stops_at_the_total_budget(tmp_path):
    asks = [Reply(429, b"slow down", {"Retry-After": "600"}) for _ in range(6)]
    with Loopback(PAGES, faults=asks) as server:
        sleeps = Sleeps()
        c = client(server, tmp_path, sleep=sleeps, max_attempts=6, max_wait_s=900.0)
        with pytest.raises(ConceptNetError, match="HTTP 429"):
            c.query(start="/c/en/boat", rel="/r/AtLocation")
    assert sleeps == [600.0, 300.0]          # Retry-After honoured, then only what the budget leaves
    assert len(server.requests) == 3
