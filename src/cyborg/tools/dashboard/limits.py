"""Connection limits for the dashboard's HTTP server: no socket is held for nothing.

uvicorn keeps a connection that never sends a request forever, and has no cap
on connections short of answering 503 to everyone. `ConnectionLimits` gives
its h11 protocol:

- a cap: past `max_connections` open HTTP connections, a new one evicts the
  longest-waiting connection that has no request in progress (one that sent
  nothing or half a header), or is closed itself when every one is busy. The
  descriptors therefore never run out and a real request still gets in;
- timeouts in real seconds (a thread ticks them, so they hold on simulated
  time too): a connection waiting for its request (idle, or half-sent headers)
  longer than `request_timeout`, or a request whose body stops arriving for
  that long, is closed.

Each eviction and timeout is counted in the refusal log.
"""

from __future__ import annotations

import asyncio
import threading
import time
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol

from cyborg.tools.dashboard.guard import RefusalLog

MAX_CONNECTIONS = 256
REQUEST_TIMEOUT = 10.0


class ConnectionLimits:
    def __init__(
        self,
        refusals: RefusalLog,
        max_connections: int = MAX_CONNECTIONS,
        request_timeout: float = REQUEST_TIMEOUT,
    ) -> None:
        self.refusals = refusals
        self.max_connections = max_connections
        self.request_timeout = request_timeout
        self.open: dict[LimitedH11Protocol, None] = {}
        """Open HTTP connections, oldest first (dicts keep insertion order)."""
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def protocol_class(self) -> type[LimitedH11Protocol]:
        limits = self

        class Protocol(LimitedH11Protocol):
            pass

        Protocol.limits = limits
        return Protocol

    # -- bookkeeping, on the server's loop -----------------------------------
    def opened(self, protocol: LimitedH11Protocol) -> None:
        self.open[protocol] = None
        if len(self.open) <= self.max_connections:
            return
        victim = next((p for p in self.open if p.waiting), None)
        if victim is None:
            victim = protocol
        self.refusals.refuse("a connection over the limit", f"{self.max_connections} open")
        victim.drop()

    def closed(self, protocol: LimitedH11Protocol) -> None:
        self.open.pop(protocol, None)

    def sweep(self) -> None:
        now = time.monotonic()
        for protocol in list(self.open):
            if now - protocol.last_activity > self.request_timeout and (
                protocol.waiting or not protocol.responding
            ):
                self.refusals.refuse("a connection that sent no request in time")
                protocol.drop()

    # -- the real-time ticker -------------------------------------------------
    def start(self, loop: asyncio.AbstractEventLoop) -> None:
        if self._thread is not None:
            return

        def tick() -> None:
            while not self._stop.wait(min(1.0, self.request_timeout / 4)):
                try:
                    loop.call_soon_threadsafe(self.sweep)
                except RuntimeError:  # the loop is closed
                    return

        self._thread = threading.Thread(target=tick, daemon=True, name="dashboard-limits")
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None


class LimitedH11Protocol(H11Protocol):
    """uvicorn's h11 protocol, reporting to `limits` (set on the subclass per server)."""

    limits: ConnectionLimits

    def connection_made(self, transport: Any) -> None:
        super().connection_made(transport)
        self.last_activity = time.monotonic()
        self.limits.opened(self)

    def connection_lost(self, exc: Exception | None) -> None:
        self.limits.closed(self)
        super().connection_lost(exc)

    def data_received(self, data: bytes) -> None:
        self.last_activity = time.monotonic()
        super().data_received(data)

    def on_response_complete(self) -> None:
        self.last_activity = time.monotonic()
        super().on_response_complete()

    def handle_websocket_upgrade(self, event: Any) -> None:
        self.limits.closed(self)  # the websocket protocol owns the socket from here
        super().handle_websocket_upgrade(event)

    @property
    def waiting(self) -> bool:
        """No request in progress: idle, or its headers not complete yet."""
        cycle = self.cycle
        return cycle is None or bool(cycle.response_complete)

    @property
    def responding(self) -> bool:
        cycle = self.cycle
        return cycle is not None and bool(cycle.response_started)

    def drop(self) -> None:
        self.limits.closed(self)
        if self.transport is not None and not self.transport.is_closing():
            self.transport.close()
