"""Fan the bridge's changes out to websocket clients, coalescing what a slow one misses.

Each client has a pending batch and one sender task. Items append to the
batch; `pose` and `route` replace the pending one of their kind (only the
newest matters), so a client that cannot keep up with a fast simulation gets
fewer, larger messages instead of an unbounded queue. Everything runs on the
bridge node's event loop.
"""

from __future__ import annotations

import asyncio
import json
import math
from collections.abc import Awaitable, Callable
from typing import Any

from cyborg.tools.dashboard.source import Item, Source

LATEST_ONLY = frozenset(
    {"pose", "route", "state", "highlight", "emotion", "path_state", "clock", "base_goal"}
)
MAX_BATCH = 2000
"""Past this many pending items a client is sent a fresh snapshot instead."""


def to_json(data: Any) -> str:
    """JSON without NaN/Infinity (which browsers' JSON.parse refuses): they become null.

    The C encoder first (refusing non-finite numbers); only a message that has one is
    walked in Python, which costs tens of ms for a replay's snapshot."""
    try:
        return json.dumps(data, separators=(",", ":"), allow_nan=False)
    except ValueError:
        return json.dumps(_finite(data), separators=(",", ":"))


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


class ClientSession:
    def __init__(
        self,
        hub: Hub,
        send: Callable[[str], Awaitable[None]],
        watch: Callable[[list[Item]], None] | None = None,
    ) -> None:
        self.hub = hub
        self._send = send
        self._watch = watch
        """Also sees every change as it comes (the connection's drop replies)."""
        self._pending: list[Item] = []
        self._latest: dict[str, int] = {}
        self._resync = True
        self._wake = asyncio.Event()
        self._wake.set()
        self.seq = 0

    def push(self, items: list[Item]) -> None:
        if self._watch is not None:
            self._watch(items)
        for kind, data in items:
            if kind == "resync":  # the source changed as a whole (a replay's seek)
                self._resync = True
                continue
            index = self._latest.get(kind)
            if kind in LATEST_ONLY and index is not None:
                self._pending[index] = (kind, data)
                continue
            if kind in LATEST_ONLY:
                self._latest[kind] = len(self._pending)
            self._pending.append((kind, data))
        if len(self._pending) > MAX_BATCH:
            self._resync = True
            self._pending.clear()
            self._latest.clear()
        self._wake.set()

    async def run(self) -> None:
        """Send the snapshot, then each batch as it builds up, until the socket fails."""
        while True:
            await self._wake.wait()
            self._wake.clear()
            self.seq += 1
            if self._resync:
                self._resync = False
                self._pending.clear()
                self._latest.clear()
                message = {"type": "snapshot", "seq": self.seq, "data": self.hub.bridge.snapshot()}
            elif self._pending:
                batch, self._pending, self._latest = self._pending, [], {}
                message = {
                    "type": "delta",
                    "seq": self.seq,
                    "now": self.hub.bridge.now(),
                    "items": [[k, d] for k, d in batch],
                }
            else:
                continue
            await self._send(to_json(message))


class Hub:
    def __init__(self, bridge: Source) -> None:
        self.bridge = bridge
        self.sessions: set[ClientSession] = set()
        bridge.add_listener(self._broadcast)

    def _broadcast(self, items: list[Item]) -> None:
        for session in list(self.sessions):
            session.push(items)

    def open(
        self,
        send: Callable[[str], Awaitable[None]],
        watch: Callable[[list[Item]], None] | None = None,
    ) -> ClientSession:
        session = ClientSession(self, send, watch)
        self.sessions.add(session)
        return session

    def close(self, session: ClientSession) -> None:
        self.sessions.discard(session)
