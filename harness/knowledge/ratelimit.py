"""A client-side rate limit over sliding windows (per minute and per hour).

The public ConceptNet API allows about 3,600 requests an hour in bursts of up to 120 a
minute. The clock and the sleep are injected so that tests run without waiting.
"""

from __future__ import annotations

import logging
import time
from collections import deque
from collections.abc import Callable, Sequence

log = logging.getLogger(__name__)


class RateLimiter:
    """At most ``count`` calls to :meth:`acquire` in any ``seconds`` window, for each window."""

    def __init__(self, limits: Sequence[tuple[int, float]], clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep):
        if any(count < 1 or seconds <= 0 for count, seconds in limits):
            raise ValueError(f"rate limits must be positive: {limits}")
        self.limits = tuple(limits)
        self.clock, self.sleep = clock, sleep
        self._times: deque[float] = deque()

    @classmethod
    def per_minute_and_hour(cls, per_minute: int, per_hour: int, **kw) -> RateLimiter:
        return cls(((per_minute, 60.0), (per_hour, 3600.0)), **kw)

    def _wait_needed(self, now: float) -> float:
        longest = max(seconds for _, seconds in self.limits)
        while self._times and self._times[0] <= now - longest:
            self._times.popleft()
        wait = 0.0
        for count, seconds in self.limits:
            recent = [t for t in self._times if t > now - seconds]
            if len(recent) >= count:
                wait = max(wait, recent[-count] + seconds - now)
        return wait

    def acquire(self) -> None:
        """Block (through the injected sleep) until one more call fits every window."""
        while (wait := self._wait_needed(self.clock())) > 0:
            log.info("rate limit: waiting %.1f s", wait)
            self.sleep(wait)
        self._times.append(self.clock())
