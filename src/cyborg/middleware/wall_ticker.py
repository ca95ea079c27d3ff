"""Periodic callbacks on wall time, delivered on a node's loop.

Action-server heartbeats and the clients' liveness checks are about processes
being alive, not about simulated time: under `use_sim_time` a held or fast
`/clock` must neither stop heartbeats nor shorten the time a client waits
before it calls a goal LOST. One daemon thread per process ticks them.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass


@dataclass
class _Entry:
    period: float
    due: float
    callback: Callable[[], None]
    active: bool = True


class WallTicker:
    """Calls each registered `deliver(callback)` every `period` wall seconds."""

    def __init__(self, deliver: Callable[[Callable[[], None]], None], resolution: float = 0.02):
        self._deliver = deliver
        self._resolution = resolution
        self._entries: list[_Entry] = []
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def every(self, period: float, callback: Callable[[], None]) -> Callable[[], None]:
        """Register `callback`; returns a function that cancels it."""
        entry = _Entry(period, time.monotonic() + period, callback)
        with self._lock:
            self._entries.append(entry)
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="wall ticker", daemon=True)
                self._thread.start()

        def cancel() -> None:
            entry.active = False
            with self._lock:
                if entry in self._entries:
                    self._entries.remove(entry)

        return cancel

    def _run(self) -> None:
        while not self._stop.wait(self._resolution):
            now = time.monotonic()
            with self._lock:
                due = [e for e in self._entries if e.active and e.due <= now]
                for entry in due:
                    entry.due = max(entry.due + entry.period, now)
            for entry in due:
                self._deliver(entry.callback)

    def stop(self, timeout: float = 1.0) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)
