"""Message deliveries of the embedded middleware, batched into as few loop callbacks as
order allows.

A publish never runs a subscriber inline: each delivery is a loop callback. One callback
per subscription and message (the pose alone went to four subscribers at 10 Hz) cost a
loop handle each. `Deliveries` keeps the deliveries in the order they were
asked for, in batches: a delivery joins the last batch while that batch's callback is
still the last one waiting in the loop's ready queue, so nothing else (a task step, an
action's status, another node's timer) was scheduled between them and one callback
running the batch in order is exactly what the separate callbacks would have done. Any
other callback in between starts a new batch, so the order across topics, actions and
tasks stays what it was: the order the loop was asked in.
"""

from __future__ import annotations

import asyncio
from collections import deque
from typing import Protocol


class Receiver(Protocol):
    """A subscription: takes its oldest queued message to its callback (if it has one)."""

    def deliver_one(self) -> None: ...


class Deliveries:
    """The pending deliveries of one loop, as batches of receivers, in order."""

    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self._loop = loop
        self._ready: deque[asyncio.Handle] | None = getattr(loop, "_ready", None)
        """The loop's ready queue (asyncio's BaseEventLoop); None: a batch per delivery."""
        self._batch: list[Receiver] = []
        self._handle: asyncio.Handle | None = None
        self.batches = 0
        """Loop callbacks scheduled for deliveries so far."""

    def push(self, receiver: Receiver) -> None:
        """Deliver `receiver`'s next message after everything the loop was asked so far."""
        ready = self._ready
        if self._handle is not None and ready and ready[-1] is self._handle:
            self._batch.append(receiver)
            return
        batch = self._batch = [receiver]
        self._handle = self._loop.call_soon(self._run, batch)
        self.batches += 1

    def _run(self, batch: list[Receiver]) -> None:
        if batch is self._batch:
            self._handle = None
        for receiver in batch:
            receiver.deliver_one()
