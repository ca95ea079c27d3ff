"""Clocks: wall time, or simulated time driven by the event loop.

Timers always run on the loop's monotonic time; the clock maps that to
seconds since the epoch, so an operator can set the time of day (`/time 15:29`)
without disturbing running timers.
"""

from __future__ import annotations

import asyncio
import datetime as _dt
import time


class Clock:
    """Seconds since the epoch = loop time + offset."""

    simulated: bool = False

    def __init__(self, loop: asyncio.AbstractEventLoop, epoch: float | None = None) -> None:
        self._loop = loop
        start = time.time() if epoch is None else epoch
        self._offset = start - loop.time()

    def now(self) -> float:
        """Seconds since the epoch: advances with the loop's time, jumps only on `set_datetime`."""
        return self._loop.time() + self._offset

    def datetime(self) -> _dt.datetime:
        """Local naive datetime of `now()`."""
        return _dt.datetime.fromtimestamp(self.now())

    def set_datetime(self, when: _dt.datetime) -> None:
        """Jump the clock to `when` (a naive local datetime or an aware one)."""
        self._offset = when.timestamp() - self._loop.time()


class WallClock(Clock):
    """The real time of day: a real-time loop's clock set to the epoch at creation."""

    simulated = False


class SimClock(Clock):
    """Simulated time: the loop's virtual time plus a start epoch."""

    simulated = True


DEFAULT_SIM_START = _dt.datetime(2026, 12, 14, 9, 0, 0)
"""Simulations start on a Monday morning unless told otherwise."""
