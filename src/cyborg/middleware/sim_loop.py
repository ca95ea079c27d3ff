"""An asyncio loop whose time is a middleware's simulated clock (`/clock`, `use_sim_time`).

Shared by the ROS adapters: every node API timer and sleep runs on the loop's
`time()`. Under simulated time the loop is a `SimTimeLoop` whose `time()` is the
latest `/clock` value, set by the adapter's `/clock` subscription (from the
middleware's thread) with `advance`, which wakes the loop so due timers fire.

Limits (documented in docs/ros.md): a process waits (bounded) for the first
`/clock` message at start; without one, time is 0 and nothing timed fires; if
`/clock` stops, time stops; a jump backwards (a restarted simulation) holds
timers until the clock catches up; a jump forwards makes periodic timers
catch up on the ticks they missed.
"""

from __future__ import annotations

import asyncio
import threading

from cyborg.node.clock import Clock, SimClock, WallClock


class SimTimeLoop(asyncio.SelectorEventLoop):
    """An event loop whose time is the simulated clock (seconds since the epoch)."""

    def __init__(self) -> None:
        super().__init__()
        self._sim_now = 0.0
        self._lock = threading.Lock()
        self.ticking = threading.Event()
        """Set by the first `/clock` message."""

    def time(self) -> float:
        return self._sim_now

    def advance(self, stamp: float) -> None:
        """Set the clock (any thread); wakes the loop so due timers run."""
        with self._lock:
            self._sim_now = stamp
        self.ticking.set()
        if not self.is_closed():
            try:
                self.call_soon_threadsafe(_noop)
            except RuntimeError:  # closed meanwhile
                pass


def _noop() -> None:
    pass


def make_clock(loop: asyncio.AbstractEventLoop) -> Clock:
    """The node clock of a loop: the loop's time itself when simulated, else wall time."""
    if isinstance(loop, SimTimeLoop):
        return SimClock(loop, loop.time())
    return WallClock(loop)
