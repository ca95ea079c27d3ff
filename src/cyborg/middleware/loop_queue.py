"""A subscription's bounded queue, and its hand-off from middleware threads to the loop.

Every middleware keeps a subscription's messages in a queue of `queue_size` that
drops the oldest when full, counts the drops and warns at the 1st, 10th, 100th,
1000th and every 10000th. `LoopQueue` adds the ROS adapters' hand-off: filled
on the middleware's threads, drained on the loop with one scheduled call per batch,
each item leaving the queue only when it is delivered.
"""

from __future__ import annotations

import logging
import threading
from collections import deque
from collections.abc import Callable
from typing import Generic, TypeVar

T = TypeVar("T")


class DropOldest(Generic[T]):
    """A deque bounded at `size` (at least 1) that drops and counts its oldest item."""

    def __init__(self, topic: str, size: int, log: logging.Logger) -> None:
        self.topic = topic
        self.size = max(1, size)
        self.items: deque[T] = deque()
        self.dropped = 0
        self._log = log

    def append(self, item: T) -> None:
        if len(self.items) >= self.size:
            self.items.popleft()
            self.dropped += 1
            if self.dropped in (1, 10, 100, 1000) or self.dropped % 10000 == 0:
                self._log.warning(
                    "%s: subscriber too slow, %d messages dropped", self.topic, self.dropped
                )
        self.items.append(item)


class LoopQueue(DropOldest[T]):
    """Filled from any thread; `schedule(drain)` is asked once per batch and `drain`
    hands each item to `deliver` on the loop, stopping once the queue is closed."""

    def __init__(
        self,
        topic: str,
        size: int,
        log: logging.Logger,
        schedule: Callable[[Callable[[], None]], None],
        deliver: Callable[[T], None],
    ) -> None:
        super().__init__(topic, size, log)
        self.closed = False
        self._schedule = schedule
        self._deliver = deliver
        self._lock = threading.Lock()
        self._scheduled = False

    def put(self, item: T) -> None:  # a middleware thread
        with self._lock:
            self.append(item)
            if self._scheduled:
                return
            self._scheduled = True
        self._schedule(self.drain)

    def drain(self) -> None:  # the loop
        """Deliver what is queued now, taking each item off the queue only when its turn
        comes: what waits stays in the bounded queue, so a slow callback makes the queue
        drop its oldest, not a batch taken out beside it (that held up to twice
        `queue_size`). Items that arrive meanwhile wait for the next scheduled call, so a
        busy topic never keeps the loop from its other work."""
        with self._lock:
            turn = len(self.items)
        for _ in range(turn):
            with self._lock:
                if self.closed or not self.items:
                    break
                item = self.items.popleft()
            self._deliver(item)
        with self._lock:
            again = bool(self.items) and not self.closed
            self._scheduled = again
        if again:
            self._schedule(self.drain)

    def close(self) -> None:
        self.closed = True
        with self._lock:
            self.items.clear()
