"""The websocket protocol: nothing is answered or held for a socket without the secret.

uvicorn's sans-I/O websocket protocol answers every ping as it arrives; a client
that never reads makes it queue the pongs without end (RSS grows, and the loop
is too busy for an embedded system's simulated clock to advance). Until the app
marks the socket authenticated (`AUTHENTICATED` in its scope, called once the
secret checked out), `GatedWebSocketProtocol`:

- is counted in `ConnectionLimits.pending` (per peer and in all) from its
  upgrade, and closed `auth_timeout` real seconds later;
- answers no ping: a control frame before the secret closes the socket;
- reads no more than the one message the app is waiting for (uvicorn pauses
  reading after each message until the app takes it).
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from typing import Any, cast

from uvicorn.protocols.websockets.websockets_sansio_impl import WebSocketsSansIOProtocol
from websockets.frames import Frame

from cyborg.tools.dashboard.limits import ConnectionLimits
from cyborg.tools.dashboard.throttle import peer_key

AUTHENTICATED = "cyborg.authenticated"
"""Scope key: the app calls `scope[AUTHENTICATED]()` once the secret checked out."""


class GatedWebSocketProtocol(WebSocketsSansIOProtocol):
    """uvicorn's websocket protocol, held to `limits` until authenticated (see the module)."""

    limits: ConnectionLimits

    @classmethod
    def bound(cls, limits: ConnectionLimits) -> type[GatedWebSocketProtocol]:
        """This class reporting to `limits` (one class per server)."""

        class Protocol(cls):  # type: ignore[valid-type, misc]
            pass

        Protocol.limits = limits
        return cast(type[GatedWebSocketProtocol], Protocol)

    def connection_made(self, transport: Any) -> None:
        super().connection_made(transport)
        self.authenticated = False
        self.peer = peer_key(self.client)
        self.opened_at = time.monotonic()
        self.limits.websocket_opened(self)

    def connection_lost(self, exc: Exception | None) -> None:
        self.limits.websocket_done(self)
        super().connection_lost(exc)

    def handle_connect(self, event: Any) -> None:
        super().handle_connect(event)
        scope = getattr(self, "scope", None)
        if scope is not None:  # the app's task has not run yet: it sees the key
            cast(dict[str, Callable[[], None]], scope)[AUTHENTICATED] = self.mark_authenticated

    def mark_authenticated(self) -> None:
        """The secret checked out: from now on this is an operator's websocket."""
        self.authenticated = True
        self.limits.websocket_done(self)

    def handle_ping(self) -> None:
        if not self.authenticated:
            self._refuse_control("a websocket ping before the secret")
            return
        super().handle_ping()

    def handle_pong(self, event: Frame) -> None:
        if not self.authenticated:
            self._refuse_control("a websocket pong before the secret")
            return
        super().handle_pong(event)

    def _refuse_control(self, reason: str) -> None:
        self.limits.refusals.refuse(reason)
        self.drop()

    def expire(self) -> None:
        """Past its deadline: a close frame saying why (4401, as for a wrong first message),
        then the socket is closed."""
        if self.handshake_complete and not self.close_sent and not self.transport.is_closing():
            with contextlib.suppress(Exception):
                self.conn.send_close(4401, "token required")
                self.transport.write(b"".join(self.conn.data_to_send()))
        self.drop()

    def drop(self) -> None:
        """Close the socket at once, sending nothing queued (a pong included)."""
        self.limits.websocket_done(self)
        self.close_sent = True
        if self.transport is not None and not self.transport.is_closing():
            self.transport.close()
