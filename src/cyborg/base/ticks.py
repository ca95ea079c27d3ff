"""The simulated base's control ticks: 10 Hz while there is something to do, seldom at rest.

A robot standing still with no goal computes the same pose every tick; ticking it at
10 Hz made 25,012 of the 36,001 ticks of a seeded hour. `ControlTicks` keeps
one fixed grid of node time (tick `k` at `start + k * dt`, the first at once), runs
every tick of it while the base is busy and, once `tick` reports the base at rest, only
every `keepalive`-th tick until `wake()` says something may move it (a goal, wander).
A woken base goes on at the next tick of the same grid, so a run that skips resting
ticks and one that runs them all end in the same pose (tests/base/test_ticks.py).

Each tick is a loop timer calling `tick` directly: no extra loop turn per tick.
"""

from __future__ import annotations

import asyncio
import math
from collections.abc import Callable

from cyborg.node.api import Node

Tick = Callable[[int], bool]
"""Called with the tick's index on the grid (the first tick is 1); True when the base
is at rest after it (standing still, nothing to do), so ticks may be skipped."""


class ControlTicks:
    """Runs `tick` on the grid of `dt` seconds of `node`'s loop time, skipping resting ticks.

    `keepalive` is how many grid ticks a resting base waits between two ticks (1: never
    skip one, the base before ControlTicks and the reference of the property test)."""

    def __init__(self, node: Node, dt: float, tick: Tick, keepalive: int) -> None:
        if dt <= 0 or keepalive < 1:
            raise ValueError("ticks need dt > 0 and keepalive >= 1")
        self._node = node
        self._dt = dt
        self._tick = tick
        self._keepalive = keepalive
        self._start = 0.0
        self._done = 0
        """Index of the last tick that ran (0: none yet)."""
        self._next = 0
        """Index of the tick scheduled next (0: not started)."""
        self._handle: asyncio.Handle | None = node.loop.call_soon(self._begin)
        self._cancelled = False
        self.skipped = 0
        """Grid ticks not run because the base was at rest."""

    def cancel(self) -> None:
        """Stop ticking (the node is closing)."""
        self._cancelled = True
        if self._handle is not None:
            self._handle.cancel()
            self._handle = None

    @property
    def resting(self) -> bool:
        """Whether the next scheduled tick is a keep-alive one (ticks are being skipped)."""
        return self._next > self._done + 1

    def wake(self) -> None:
        """Something may move the base: tick again from the next tick of the grid."""
        if self._cancelled or not self.resting or self._handle is None:
            return
        due = math.ceil((self._node.loop.time() - self._start) / self._dt - 1e-6) + 1
        index = max(self._done + 1, due)
        if index >= self._next:
            return
        self._handle.cancel()
        self._schedule(index)

    def _begin(self) -> None:
        self._start = self._node.loop.time()
        self._next = 1
        self._run()

    def _schedule(self, index: int) -> None:
        self._next = index
        when = self._start + (index - 1) * self._dt
        self._handle = self._node.loop.call_at(when, self._run)

    def _run(self) -> None:
        self._handle = None
        if self._cancelled or self._node.closed:
            return
        index = self._next
        self.skipped += index - self._done - 1
        self._done = index
        try:
            resting = self._tick(index)
        except Exception:
            self._node.log.exception("control tick failed")
            resting = False
        if resting:
            self._schedule(index + self._keepalive - index % self._keepalive)
        else:
            self._schedule(index + 1)
