"""Logging that cannot flood: the first few occurrences, then every Nth."""

from __future__ import annotations

import logging
from collections import Counter


class RateLimitedLog:
    """For messages that may repeat without bound (e.g. once per message received): each key
    is logged its first `first` times, then every `every`th time."""

    def __init__(self, log: logging.Logger, first: int = 5, every: int = 1000) -> None:
        self._log = log
        self._first = first
        self._every = every
        self.counts: Counter[str] = Counter()

    def log(self, level: int, key: str, msg: str, *args: object) -> None:
        """Count `key` and log `msg % args` at `level` if due; later lines say how many so far."""
        self.counts[key] += 1
        n = self.counts[key]
        if n <= self._first or n % self._every == 0:
            suffix = f" ({n} so far)" if n > self._first else ""
            self._log.log(level, msg + suffix, *args)
