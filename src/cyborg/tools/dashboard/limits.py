"""Connection limits for the dashboard's HTTP server: no socket is held for nothing.

uvicorn keeps a connection that never sends a request forever, and has no cap
on connections short of answering 503 to everyone. `ConnectionLimits` gives
its h11 protocol, and the websocket protocol a connection upgrades to
(`gate.py`):

- a cap: past `max_connections` open HTTP connections, a new one evicts the
  longest-waiting connection that has no request in progress (one that sent
  nothing or half a header), else the oldest whose body is still arriving
  (256 slow bodies shut everyone out), or is closed itself when every one is
  being answered. The descriptors therefore never run out and a real request
  still gets in;
- total deadlines in real seconds that no byte resets (a thread ticks them,
  so they hold on simulated or paused time too): the headers of a request
  must be complete `header_timeout` after the connection started waiting for
  them, its body `body_timeout` after its headers;
- websockets that have not presented the secret are counted from their
  upgrade: at most `max_pending_per_peer` per peer address and
  `max_pending` in all (a new one evicts the oldest), each closed
  `auth_timeout` real seconds after it connected.

Each eviction and timeout is counted in the refusal log (one line per
interval, no traceback).
"""

from __future__ import annotations

import asyncio
import threading
import time
from dataclasses import dataclass
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol

from cyborg.tools.dashboard.guard import RefusalLog


@dataclass(frozen=True)
class Limits:
    """The numbers, in one place (docs/operator-tools.md lists them); tests shorten the
    deadlines to keep their wall time small."""

    max_connections: int = 256
    header_timeout: float = 10.0
    """Real seconds from waiting for a request to its complete headers."""
    body_timeout: float = 10.0
    """Real seconds from a request's headers to the end of its body."""
    auth_timeout: float = 5.0
    """Real seconds a websocket has, from its upgrade, to present the secret."""
    max_pending: int = 64
    """Websockets without the secret yet, from all peers."""
    max_pending_per_peer: int = 8
    """Websockets without the secret yet, from one peer address."""


class ConnectionLimits:
    """The live counts and the real-time ticker that enforces `Limits`."""

    def __init__(self, refusals: RefusalLog, limits: Limits | None = None) -> None:
        self.refusals = refusals
        self.limits = limits or Limits()
        self.open: dict[LimitedH11Protocol, None] = {}
        """Open HTTP connections, oldest first (dicts keep insertion order)."""
        self.pending: dict[Any, None] = {}
        """Upgraded websockets that have not presented the secret, oldest first."""
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def protocol_class(self) -> type[LimitedH11Protocol]:
        """uvicorn's h11 protocol bound to these limits (one class per server)."""
        limits = self

        class Protocol(LimitedH11Protocol):
            pass

        Protocol.limits = limits
        return Protocol

    # -- bookkeeping, on the server's loop -----------------------------------
    def opened(self, protocol: LimitedH11Protocol) -> None:
        self.open[protocol] = None
        if len(self.open) <= self.limits.max_connections:
            return
        others = [p for p in self.open if p is not protocol]
        victim = next((p for p in others if p.waiting), None)
        if victim is None:  # a body still arriving has not reached the app's work yet
            victim = next((p for p in others if p.receiving_body), protocol)
        self.refusals.refuse("a connection over the limit", f"{self.limits.max_connections} open")
        victim.drop()

    def closed(self, protocol: LimitedH11Protocol) -> None:
        self.open.pop(protocol, None)

    def websocket_opened(self, protocol: Any) -> None:
        """A websocket upgraded and has no secret yet: count it, evicting past the caps."""
        self.pending[protocol] = None
        peer = protocol.peer
        same = [p for p in self.pending if p.peer == peer]
        if len(same) > self.limits.max_pending_per_peer:
            self.refusals.refuse(
                "a websocket without the secret over the per-peer limit",
                f"{self.limits.max_pending_per_peer} from one address",
            )
            same[0].drop()
        if len(self.pending) > self.limits.max_pending:
            self.refusals.refuse(
                "a websocket without the secret over the limit", f"{self.limits.max_pending} open"
            )
            next(iter(self.pending)).drop()

    def websocket_done(self, protocol: Any) -> None:
        """It presented the secret, or closed: no longer pending."""
        self.pending.pop(protocol, None)

    def sweep(self) -> None:
        """Close whatever is past its deadline (run by the ticker, on the loop)."""
        now = time.monotonic()
        limits = self.limits
        for protocol in list(self.open):
            if protocol.waiting and now - protocol.waiting_since > limits.header_timeout:
                self.refusals.refuse("a connection that sent no request in time")
                protocol.drop()
            elif protocol.receiving_body and now - protocol.body_since > limits.body_timeout:
                self.refusals.refuse("a request whose body did not arrive in time")
                protocol.drop()
        for websocket in list(self.pending):
            if now - websocket.opened_at > limits.auth_timeout:
                self.refusals.refuse("a websocket without the secret in time")
                websocket.expire()

    # -- the real-time ticker -------------------------------------------------
    def start(self, loop: asyncio.AbstractEventLoop) -> None:
        """Tick the deadlines from a thread, in real time, whatever the loop's clock says."""
        if self._thread is not None:
            return
        shortest = min(self.limits.header_timeout, self.limits.body_timeout)
        period = min(1.0, shortest / 4, self.limits.auth_timeout / 4)

        def tick() -> None:
            while not self._stop.wait(period):
                try:
                    loop.call_soon_threadsafe(self.sweep)
                except RuntimeError:  # the loop is closed
                    return

        self._thread = threading.Thread(target=tick, daemon=True, name="dashboard-limits")
        self._thread.start()

    def stop(self) -> None:
        """End the ticker (the server stopped)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None


class LimitedH11Protocol(H11Protocol):
    """uvicorn's h11 protocol, reporting to `limits` (set on the subclass per server)."""

    limits: ConnectionLimits

    def connection_made(self, transport: Any) -> None:
        super().connection_made(transport)
        self.waiting_since = self.body_since = time.monotonic()
        self._cycle_seen: Any = None
        self.limits.opened(self)

    def connection_lost(self, exc: Exception | None) -> None:
        self.limits.closed(self)
        super().connection_lost(exc)

    def handle_events(self) -> None:
        super().handle_events()
        if self.cycle is not None and self.cycle is not self._cycle_seen:
            self._cycle_seen = self.cycle  # its headers are complete: the body's clock starts
            self.body_since = time.monotonic()

    def on_response_complete(self) -> None:
        self.waiting_since = time.monotonic()  # the next request's clock starts
        super().on_response_complete()

    def handle_websocket_upgrade(self, event: Any) -> None:
        self.limits.closed(self)  # the websocket protocol counts the socket from here
        super().handle_websocket_upgrade(event)

    @property
    def waiting(self) -> bool:
        """No request in progress: idle, or its headers not complete yet."""
        cycle = self.cycle
        return cycle is None or bool(cycle.response_complete)

    @property
    def receiving_body(self) -> bool:
        """A request whose body is still arriving (and no answer started)."""
        cycle = self.cycle
        return (
            cycle is not None
            and bool(cycle.more_body)
            and not cycle.response_started
            and not cycle.response_complete
        )

    def drop(self) -> None:
        """Close the socket now (evicted or past a deadline)."""
        self.limits.closed(self)
        if self.transport is not None and not self.transport.is_closing():
            self.transport.close()
