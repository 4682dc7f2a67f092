"""A client for ConceptNet 5's ``/query`` endpoint: retries, rate limit, cache, offline mode.

The public API is often down (500/502) and rate-limited, so the client

- retries connection errors, timeouts, truncated bodies, 429 and 5xx with exponential backoff,
  waiting at least what ``Retry-After`` asks;
- keeps under a client-side rate limit (per minute and per hour);
- follows ``view.nextPage`` (a relative path, absent on the last page);
- caches every page in SQLite under its normalised request, so a second run asks nothing;
- in offline mode answers from the cache only, naming the request it lacks.

:class:`ApiRelations` reads AtLocation and RelatedTo edges through the client as a relation
source for the direct retrieval levels, and copies them into the relation store.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from datetime import datetime, timezone
from email.utils import parsedate_to_datetime

import requests
import tenacity

from harness.config import KnowledgeConfig
from harness.knowledge.answer_cache import AnswerCache, request_key
from harness.knowledge.ratelimit import RateLimiter
from harness.knowledge.store import AT_LOCATION, RELATED_TO, Edge, RelationStore
from harness.knowledge.uri import strip_sense

log = logging.getLogger(__name__)

#: Pages one query may take (ConceptNet's largest nodes have some 10^5 edges: 100 pages of 1000).
MAX_PAGES = 1000


class ConceptNetError(RuntimeError):
    """The API answered with an error that retrying does not fix, or kept failing."""


class OfflineMiss(ConceptNetError):
    """Offline mode, and the cache does not hold this request."""


class TransientError(ConceptNetError):
    """A failure worth retrying; ``retry_after`` is the server's Retry-After, in seconds."""

    def __init__(self, message: str, retry_after: float | None = None):
        super().__init__(message)
        self.retry_after = retry_after


def retry_after_seconds(value: str | None) -> float | None:
    """``Retry-After`` as seconds: a number, or an HTTP date from now."""
    if not value:
        return None
    value = value.strip()
    try:
        return max(0.0, float(value))
    except ValueError:
        pass
    try:
        when = parsedate_to_datetime(value)
    except (TypeError, ValueError):
        return None
    if when.tzinfo is None:
        when = when.replace(tzinfo=timezone.utc)
    return max(0.0, (when - datetime.now(timezone.utc)).total_seconds())


class ConceptNetClient:
    """``/query`` answers, every page cached; ``requests_made`` counts real HTTP requests."""

    def __init__(self, base_url: str, cache: AnswerCache, *, timeout_s: float = 30.0,
                 limiter: RateLimiter | None = None, offline: bool = False, max_attempts: int = 6,
                 page_limit: int = 1000, backoff_s: float = 1.0, max_backoff_s: float = 60.0,
                 max_wait_s: float = 900.0,
                 sleep: Callable[[float], None] = time.sleep, session: requests.Session | None = None):
        self.base_url = base_url.rstrip("/")
        self.cache = cache
        self.timeout_s = timeout_s
        self.limiter = limiter
        self.offline = offline
        self.page_limit = page_limit
        self.session = session or requests.Session()
        self.requests_made = 0
        self._retrying = tenacity.Retrying(
            retry=tenacity.retry_if_exception_type(TransientError),
            # at most max_attempts tries, and never more than max_wait_s of waiting in all
            stop=tenacity.stop_after_attempt(max_attempts) | (lambda state: state.idle_for >= max_wait_s),
            wait=self._wait_strategy(tenacity.wait_exponential(multiplier=backoff_s, max=max_backoff_s), max_wait_s),
            sleep=sleep, reraise=True,
            before_sleep=lambda s: log.warning("ConceptNet: %s; retry %d after %.1f s",
                                               s.outcome.exception(), s.attempt_number, s.next_action.sleep))

    @classmethod
    def from_config(cls, cfg: KnowledgeConfig, clock: Callable[[], float] = time.monotonic,
                    sleep: Callable[[float], None] = time.sleep) -> ConceptNetClient:
        limiter = RateLimiter.per_minute_and_hour(cfg.requests_per_minute, cfg.requests_per_hour,
                                                  clock=clock, sleep=sleep)
        return cls(cfg.conceptnet_url, AnswerCache(cfg.cache), timeout_s=cfg.timeout_s, limiter=limiter,
                   offline=cfg.offline, max_attempts=cfg.max_attempts, page_limit=cfg.page_limit,
                   max_wait_s=cfg.max_wait_s, sleep=sleep)

    @staticmethod
    def _wait_strategy(backoff: Callable, max_wait_s: float) -> Callable:
        """Exponential backoff, at least what Retry-After asks, never past the total budget."""
        def wait(state: tenacity.RetryCallState) -> float:
            exc = state.outcome.exception() if state.outcome else None
            asked = getattr(exc, "retry_after", None) or 0.0
            return min(max(backoff(state), asked), max(0.0, max_wait_s - state.idle_for))
        return wait

    # ------------------------------------------------------------------ queries

    def query(self, **params: str) -> list[dict]:
        """Every edge ``/query`` gives for ``params`` (e.g. ``node=/c/en/boat, rel=/r/RelatedTo``),
        all pages followed."""
        key: str | None = request_key("/query", {"limit": self.page_limit, **params})
        edges: list[dict] = []
        seen: set[str] = set()
        while key is not None:
            if key in seen or len(seen) >= MAX_PAGES:
                raise ConceptNetError(f"GET {self.base_url + key}: pagination does not end "
                                      f"({len(seen)} pages; a nextPage link repeats an earlier page)")
            seen.add(key)
            page = self.page(key)
            edges.extend(page.get("edges", []))
            next_page = (page.get("view") or {}).get("nextPage")
            key = request_key(next_page) if next_page else None
        return edges

    def page(self, key: str) -> dict:
        """One answer, from the cache (keyed by the full URL: another server is another cache
        entry) or the server (then cached)."""
        url = self.base_url + key
        cached = self.cache.get(url)
        if cached is not None:
            return cached
        if self.offline:
            raise OfflineMiss(f"offline, and the ConceptNet cache {self.cache.path} has no answer for "
                              f"GET {url}{self.cache.damage(url)}; run once online (knowledge.offline: false) "
                              "to fill it")
        answer = self._retrying(self._fetch, key)
        self.cache.put(url, answer)
        return answer

    def _fetch(self, key: str) -> dict:
        if self.limiter is not None:
            self.limiter.acquire()
        url = self.base_url + key
        self.requests_made += 1
        try:
            response = self.session.get(url, timeout=self.timeout_s, headers={"Accept": "application/json"})
        except requests.Timeout as exc:
            raise TransientError(f"GET {url}: no answer within {self.timeout_s} s ({type(exc).__name__})") from None
        except (requests.exceptions.MissingSchema, requests.exceptions.InvalidSchema,
                requests.exceptions.InvalidURL) as exc:
            raise ConceptNetError(f"knowledge.conceptnet_url {self.base_url!r} is not a usable URL: {exc}") from None
        except (requests.ConnectionError, requests.exceptions.ChunkedEncodingError,
                requests.exceptions.ContentDecodingError) as exc:
            raise TransientError(f"GET {url}: {type(exc).__name__}: {exc}") from None
        if response.status_code == 429 or response.status_code >= 500:
            raise TransientError(f"GET {url}: HTTP {response.status_code}",
                                 retry_after_seconds(response.headers.get("Retry-After")))
        if response.status_code != 200:
            raise ConceptNetError(f"GET {url}: HTTP {response.status_code}: {response.text[:200]}")
        try:
            answer = response.json()
        except ValueError:
            raise TransientError(f"GET {url}: the answer is not complete JSON "
                                 f"({len(response.content)} bytes)") from None
        if not isinstance(answer, dict) or not isinstance(answer.get("edges", []), list):
            raise ConceptNetError(f"GET {url}: not a ConceptNet query answer")
        return answer


def edge_from_json(edge: dict) -> Edge | None:
    """A kept English edge from an API edge object, else None."""
    try:
        return Edge.english(edge["rel"]["@id"], edge["start"]["@id"], edge["end"]["@id"],
                            edge["end"].get("label"), edge.get("weight", 1.0))
    except (KeyError, TypeError):
        log.warning("ConceptNet: skipping a malformed edge %r", edge.get("@id") if isinstance(edge, dict) else edge)
        return None


class ApiRelations:
    """AtLocation and RelatedTo edges through the API (cached), mirrored into a relation store."""

    def __init__(self, client: ConceptNetClient, store: RelationStore | None = None):
        self.client = client
        self.store = store

    def _edges(self, **params: str) -> list[Edge]:
        edges = [e for e in map(edge_from_json, self.client.query(**params)) if e is not None]
        if self.store is not None:
            self.store.add(edges)
        return edges

    def location_labels(self, concept: str) -> list[str]:
        concept = strip_sense(concept)
        return [e.end_label for e in self._edges(start=concept, rel=AT_LOCATION)
                if e.rel == AT_LOCATION and e.start == concept]

    def related(self, concept: str, symmetric: bool = True) -> list[str]:
        """``node=`` finds RelatedTo edges either way round; ``start=`` only outgoing ones
        (the authors' query)."""
        concept = strip_sense(concept)
        edges = self._edges(**{"node" if symmetric else "start": concept, "rel": RELATED_TO, "other": "/c/en"})
        out = []
        for e in edges:
            if e.rel != RELATED_TO:
                continue
            if e.start == concept:
                out.append(e.end)
            elif symmetric and e.end == concept:
                out.append(e.start)
        return list(dict.fromkeys(c for c in out if c != concept))
