"""Headers on every HTTP answer: no framing by any page, a strict CSP, no referrer.

A page on another port framed the dashboard invisibly and took the operator's
click (clickjacking): `X-Frame-Options: DENY` and `frame-ancestors 'none'`
forbid any frame. The page loads only its own script, style and data (no
inline script or style, checked in Chromium by the browser tests), so the
CSP allows nothing else; `Referrer-Policy: no-referrer` keeps a `?token=`
address out of any request the page might make elsewhere.
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable, MutableMapping
from typing import Any

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]

CONTENT_SECURITY_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'"
)
SECURITY_HEADERS: tuple[tuple[bytes, bytes], ...] = (
    (b"x-frame-options", b"DENY"),
    (b"content-security-policy", CONTENT_SECURITY_POLICY.encode()),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
)


class SecurityHeaders:
    """ASGI middleware, outermost: every HTTP answer (refusals too) gets `SECURITY_HEADERS`."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            send = with_security_headers(send)
        await self.app(scope, receive, send)


def with_security_headers(send: Send) -> Send:
    """`send`, adding `SECURITY_HEADERS` to the start of every HTTP response."""

    async def secured(message: Message) -> None:
        if message["type"] == "http.response.start":
            message = {**message, "headers": [*message.get("headers", ()), *SECURITY_HEADERS]}
        await send(message)

    return secured
