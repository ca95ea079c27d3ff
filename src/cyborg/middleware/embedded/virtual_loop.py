"""An asyncio event loop on virtual time.

asyncio asks its selector to wait until the next timer is due; this loop's
selector polls the real file descriptors and then, instead of sleeping, moves
virtual time forward by the wait (or by `rate` times the real time waited when
the simulation is paced; not at all while paused, except for a granted step).
Everything else is stock asyncio, so ordering is
FIFO per loop iteration and a run is deterministic for the same inputs.
"""

from __future__ import annotations

import asyncio
import selectors
import time
from typing import Any

POLL_EVERY = 0.001
"""Wall seconds between looks at the real file descriptors while the loop has work."""


class _VirtualSelector(selectors.BaseSelector):
    def __init__(self, loop_ref: VirtualTimeLoop) -> None:
        self._real = selectors.DefaultSelector()
        self._loop = loop_ref
        self._polled = -1.0

    def _poll_now(self) -> list[tuple[selectors.SelectorKey, int]]:
        """The ready file descriptors, looked at no more than once a `POLL_EVERY`: a
        flat-out simulation turns the loop ~30 times a simulated second with nothing to
        read (a dashboard's socket waits at most a millisecond more)."""
        now = time.monotonic()
        if now - self._polled < POLL_EVERY:
            return []
        self._polled = now
        return self._real.select(0)

    def register(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._real.register(fileobj, events, data)

    def unregister(self, fileobj: Any) -> selectors.SelectorKey:
        return self._real.unregister(fileobj)

    def modify(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._real.modify(fileobj, events, data)

    def get_key(self, fileobj: Any) -> selectors.SelectorKey:
        return self._real.get_key(fileobj)

    def get_map(self) -> Any:
        return self._real.get_map()

    def close(self) -> None:
        self._real.close()

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        loop = self._loop
        loop.turns += 1
        if timeout is not None and timeout <= 0:
            return self._poll_now()
        if loop.paused:
            return self._select_paused(timeout)
        rate = loop.rate
        if rate is None:  # as fast as the CPU allows
            events = self._poll_now()
            if events or timeout is None:
                return events if events or timeout is not None else self._real.select(None)
            loop.advance(timeout)
            return events
        real_timeout = None if timeout is None else timeout / rate
        start = time.monotonic()
        events = self._real.select(real_timeout)
        waited = (time.monotonic() - start) * rate
        loop.advance(waited if timeout is None else min(waited, timeout) if events else timeout)
        return events

    def _select_paused(self, timeout: float | None) -> list[tuple[selectors.SelectorKey, int]]:
        """Held: time moves only by what `step` granted, flat out; otherwise wait for I/O
        (a command to resume comes in on a socket)."""
        loop = self._loop
        if loop.step_left <= 0:
            return self._real.select(None)
        events = self._real.select(0)
        if events:
            return events
        moved = loop.step_left if timeout is None else min(timeout, loop.step_left)
        loop.step_left -= moved
        loop.advance(moved)
        return events


class VirtualTimeLoop(asyncio.SelectorEventLoop):
    """`time()` is virtual; `rate` None runs flat out, a number paces it to wall time."""

    def __init__(self, rate: float | None = None, start: float = 0.0) -> None:
        self._now = start
        self.rate = rate
        self.paused = False
        """Held by an operator (the dashboard's pause): time stands still but I/O is served."""
        self.step_left = 0.0
        """While paused: simulated seconds still to run (the dashboard's step)."""
        self.turns = 0
        """Loop iterations so far (one select each): a cost count that does not depend on
        the machine or its load, for judging a speed-up on a noisy computer."""
        super().__init__(_VirtualSelector(self))

    def time(self) -> float:
        return self._now

    def advance(self, seconds: float) -> None:
        if seconds > 0:
            self._now += seconds
