"""Logging that cannot flood: the first few occurrences, then every Nth."""

from __future__ import annotations

import logging
from collections import Counter


class RateLimitedLog:
    def __init__(self, log: logging.Logger, first: int = 5, every: int = 1000) -> None:
        self._log = log
        self._first = first
        self._every = every
        self.counts: Counter[str] = Counter()

    def log(self, level: int, key: str, msg: str, *args: object) -> None:
        self.counts[key] += 1
        n = self.counts[key]
        if n <= self._first or n % self._every == 0:
            suffix = f" ({n} so far)" if n > self._first else ""
            self._log.log(level, msg + suffix, *args)
