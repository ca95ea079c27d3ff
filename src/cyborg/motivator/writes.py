"""The motivator's database writes, grouped when they come faster than a disk should see.

Each decision changes saturations and adds a decision record: one SQLite
transaction, and so one `fsync` (about 3 ms on this project's machines). On a
robot that is one every couple of seconds; a simulation running flat out makes
hundreds a wall second, and waiting for the disk was most of its run time.
So writes go straight through while they come at most `rate` a wall second
(with bursts of `burst`), and beyond that are held and committed together by
the first decision after a wall `1 / rate` s: at most `rate` commits a wall
second, whatever the simulation's speed. What the motivator decides never
depends on these writes (its saturations live in memory); only when another
program (`cyborg motivator explain`) sees a decision moves, by at most
`1 / rate` s of wall time while a simulation runs faster than that. `flush()`
(the node calls it when it closes or its node shuts down) commits what is held.

A failed write (a locked file) keeps what it held for the next one: newer
saturations replace older ones of the same event, and of the decisions only
the last `keep` are kept, as the database keeps them.
"""

from __future__ import annotations

import json
import time
from collections import deque
from collections.abc import Callable, Iterable
from typing import Any

from cyborg.motivator.store import KEEP_DECISIONS, MotivatorStore

RATE = 2.0
"""Commits a wall second before writes are grouped."""
BURST = 10


class GroupedWrites:
    def __init__(
        self,
        store: MotivatorStore,
        *,
        rate: float = RATE,
        burst: int = BURST,
        keep: int = KEEP_DECISIONS,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.store = store
        self.rate = rate
        self.burst = burst
        self.keep = keep
        self._clock = clock
        self._tokens = float(burst)
        self._filled_at = clock()
        self._saturations: dict[int, float] = {}
        self._decisions: deque[tuple[dict[str, Any], str]] = deque(maxlen=keep)
        self.commits = 0

    @property
    def held(self) -> int:
        """Decisions waiting for the next commit."""
        return len(self._decisions)

    def add(
        self,
        saturations: Iterable[tuple[int, float]] = (),
        decision: dict[str, Any] | None = None,
        text: str | None = None,
    ) -> None:
        """Save `saturations` and record `decision` (`text`: it as JSON, if already made),
        now or grouped with later ones; raises `MotivatorStoreError` when a write tried
        now fails (what it held is kept for the next)."""
        self._saturations.update(saturations)
        if decision is not None:
            self._decisions.append((decision, json.dumps(decision) if text is None else text))
        if self._take_token():
            self.flush()

    def flush(self) -> None:
        """Commit what is held (nothing to do when nothing is)."""
        if not self._saturations and not self._decisions:
            return
        self.store.write(self._saturations.items(), self._decisions, self.keep)
        self.commits += 1
        self._saturations.clear()
        self._decisions.clear()

    def forget_saturations(self) -> None:
        """Drop the saturations held (the motivator read them again from the file)."""
        self._saturations.clear()

    def _take_token(self) -> bool:
        now = self._clock()
        self._tokens = min(float(self.burst), self._tokens + (now - self._filled_at) * self.rate)
        self._filled_at = now
        if self._tokens >= 1.0:
            self._tokens -= 1.0
            return True
        return False
