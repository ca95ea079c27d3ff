"""The server's own error lines, rate-limited: a flood cannot flood the log around its limit.

Refusals have their own rate-limited log (`guard.RefusalLog`), but what asyncio
and uvicorn log themselves does not pass it: a client that made `accept()` run
out of descriptors got one traceback per attempt (1,716 in 10 s). `RateFilter`
lets the first record of each kind through whole, then at most one per
`interval` real seconds, without its traceback and with the number held back.
"""

from __future__ import annotations

import logging
import threading
import time

INTERVAL = 10.0
LOGGERS = ("asyncio", "uvicorn.error")


class RateFilter(logging.Filter):
    """At most one record per message template per `interval` (see the module docstring)."""

    def __init__(self, interval: float = INTERVAL) -> None:
        super().__init__()
        self.interval = interval
        self._last: dict[tuple[str, str], float] = {}
        self._held: dict[tuple[str, str], int] = {}
        self._lock = threading.Lock()

    def filter(self, record: logging.LogRecord) -> bool:
        key = (record.name, str(record.msg)[:200])
        now = time.monotonic()
        with self._lock:
            last = self._last.get(key)
            if last is not None and now - last < self.interval:
                self._held[key] = self._held.get(key, 0) + 1
                return False
            first = last is None
            self._last[key] = now
            held = self._held.pop(key, 0)
            if len(self._last) > 256:  # bounded: forget the oldest kinds
                del self._last[next(iter(self._last))]
        if not first:
            record.exc_info = record.exc_text = None
            record.stack_info = None
            if held:
                record.msg = f"{record.msg} ({held} more like it since the last report)"
        return True


_installed = RateFilter()


def quiet_server_logs() -> None:
    """Put the filter on asyncio's and uvicorn's loggers (once per process)."""
    for name in LOGGERS:
        logger = logging.getLogger(name)
        if _installed not in logger.filters:
            logger.addFilter(_installed)
