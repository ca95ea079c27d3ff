"""Who may talk to the dashboard: Host and Origin rules, the token, bounded JSON, refusal log.

Every HTTP request and websocket handshake passes `Guard`, a plain ASGI
middleware, before the app sees it:

- its `Host` must name an address the server is bound to (the local address the
  connection came in on, `localhost` on loopback, this machine's name on a
  wildcard bind) or a name the operator allowed (`--allow-origin`), on the
  server's port: a DNS-rebound name is refused;
- an `Origin`, when the browser sends one, must be the page's own origin (the
  same host and port as `Host`) or one the operator allowed: another site's page,
  or a page on another port of the same host, is refused;
- with a token in force, HTTP requests carry it (query, `Authorization: Bearer`
  or the page's cookie). Websockets never count the cookie: they carry the
  secret in the handshake (query or header) or in their first message (`app.py`).

Refusals are counted per reason and logged at most once per `interval`
seconds, so a flood of bad requests cannot flood the log.
"""

from __future__ import annotations

import json
import logging
import re
import secrets
import socket
import threading
import time
from collections import Counter
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from typing import Any
from urllib.parse import parse_qs, urlsplit

from cyborg.tools.dashboard.throttle import GuessThrottle, peer_key

log = logging.getLogger("cyborg.tools.dashboard")

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]

TOKEN_COOKIE = "cyborg_dashboard_token"
MAX_JSON_DEPTH = 16
"""Commands are flat objects: nesting deeper than this is refused before parsing."""
_STRINGS = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_BRACKETS = re.compile(r"[\[\]{}]")
_HOST_NAME = re.compile(r"[a-z0-9._:\-]+")


class JsonRefused(ValueError):
    """Not JSON, or nested too deeply to be a command."""


def loads_limited(text: str, max_depth: int = MAX_JSON_DEPTH) -> Any:
    """`json.loads` that refuses nesting deeper than `max_depth` without recursing into it."""
    depth = 0
    for match in _BRACKETS.finditer(_STRINGS.sub("", text)):
        if match.group() in "[{":
            depth += 1
            if depth > max_depth:
                raise JsonRefused(f"JSON nested deeper than {max_depth} levels")
        else:
            depth -= 1
    try:
        return json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise JsonRefused("a message must be JSON") from exc


def token_ok(expected: str | None, given: str | None) -> bool:
    if expected is None:
        return True
    return given is not None and secrets.compare_digest(given.encode(), expected.encode())


def handshake_token(scope: Scope) -> str | None:
    """The token a request carries in its query or an `Authorization: Bearer` header."""
    query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
    if query.get("token"):
        return query["token"][0]
    for name, value in scope.get("headers", ()):
        if name == b"authorization":
            text = value.decode("latin-1")
            if text.lower().startswith("bearer "):
                return text[7:].strip() or None
    return None


def cookie_token(scope: Scope) -> str | None:
    for name, value in scope.get("headers", ()):
        if name == b"cookie":
            for part in value.decode("latin-1").split(";"):
                key, _, val = part.strip().partition("=")
                if key == TOKEN_COOKIE:
                    return val or None
    return None


class RefusalLog:
    """Counts refusals per reason; logs the first and then at most one line per `interval`."""

    def __init__(self, interval: float = 10.0, logger: logging.Logger = log) -> None:
        self.interval = interval
        self.logger = logger
        self.counts: Counter[str] = Counter()
        self._last = -float("inf")
        self._quiet = 0
        self._lock = threading.Lock()

    def refuse(self, reason: str, detail: str = "") -> None:
        with self._lock:
            self.counts[reason] += 1
            now = time.monotonic()
            if now - self._last < self.interval:
                self._quiet += 1
                return
            quiet, self._quiet, self._last = self._quiet, 0, now
        more = f" ({quiet} more refused since the last report)" if quiet else ""
        detail = f": {detail}" if detail else ""
        self.logger.warning("dashboard refused %s%s%s", reason, detail, more)

    @property
    def total(self) -> int:
        return sum(self.counts.values())


def _host_port(netloc: str, default_port: int | None) -> tuple[str, int | None] | None:
    try:
        parts = urlsplit("//" + netloc)
        host, port = parts.hostname, parts.port
    except ValueError:
        return None
    if not host or parts.username is not None or parts.path or parts.query:
        return None
    if not _HOST_NAME.fullmatch(host):
        return None
    return host.rstrip("."), port if port is not None else default_port


def parse_allowed(entries: Iterable[str]) -> list[tuple[str, int | None]]:
    """`--allow-origin` values (`name`, `name:port`, `http://name:port`) as (host, port)."""
    allowed = []
    for entry in entries:
        text = entry.strip()
        scheme, sep, rest = text.partition("://")
        if sep and scheme.lower() in ("http", "https"):
            text = rest.rstrip("/")
        parsed = _host_port(text, None)
        if parsed is None:
            raise ValueError(f"--allow-origin '{entry}' is not a host name, host:port or origin")
        allowed.append(parsed)
    return allowed


class Addresses:
    """The names a request may use to reach this server (see the module docstring)."""

    def __init__(self, bound_host: str, allowed: Iterable[str] = ()) -> None:
        import ipaddress

        self.extra = parse_allowed(allowed)
        names = {bound_host.strip("[]").lower()}
        try:
            address = ipaddress.ip_address(bound_host.strip("[]"))
        except ValueError:
            address = None
        self.wildcard = bool(address is not None and address.is_unspecified)
        if bound_host == "localhost" or (address is not None and address.is_loopback):
            names |= {"localhost", "127.0.0.1", "::1"}
        if self.wildcard or bound_host == "":
            self.wildcard = True
            names.add("localhost")
            hostname = socket.gethostname().lower()
            names |= {hostname, hostname + ".local"}
        self.names = names

    def _allowed_extra(self, host: str, port: int | None, local_port: int | None) -> bool:
        return any(
            host == name and port == (entry_port if entry_port is not None else local_port)
            for name, entry_port in self.extra
        )

    def _named(self, host: str, port: int | None, local: tuple[str, int] | None) -> bool:
        local_host, local_port = (local[0].lower(), local[1]) if local else (None, None)
        if self._allowed_extra(host, port, local_port):
            return True
        if port != local_port:
            return False
        if host in self.names or host == local_host:
            return True
        if self.wildcard:  # an address literal of this machine cannot be DNS-rebound
            import ipaddress

            try:
                ipaddress.ip_address(host)
            except ValueError:
                return False
            return True
        return False

    def problem(self, scope: Scope) -> str | None:
        """Why this request must be refused (a short reason), or None."""
        host_header = origin = None
        for name, value in scope.get("headers", ()):
            if name == b"host":
                host_header = value.decode("latin-1")
            elif name == b"origin":
                origin = value.decode("latin-1")
        local = scope.get("server")
        if host_header is None:
            return "a request without a Host header"
        host = _host_port(host_header, 80)
        if host is None or not self._named(host[0], host[1], local):
            return f"a request for a foreign Host '{host_header[:80]}'"
        if origin is None:
            return None
        scheme, sep, rest = origin.partition("://")
        parsed = (
            _host_port(rest, 443 if scheme.lower() == "https" else 80)
            if sep and scheme.lower() in ("http", "https")
            else None
        )
        if parsed is None:
            return f"a request from the origin '{origin[:80]}'"
        local_port = local[1] if local else None
        if parsed == host or self._allowed_extra(parsed[0], parsed[1], local_port):
            return None
        return f"a request from another origin '{origin[:80]}'"


class Guard:
    """ASGI middleware: Host/Origin on everything, the token on HTTP, wrong guesses
    throttled per peer (see the module docstring)."""

    def __init__(
        self,
        app: ASGIApp,
        *,
        addresses: Addresses,
        token: str | None,
        refusals: RefusalLog,
        throttle: GuessThrottle | None = None,
    ) -> None:
        self.app = app
        self.addresses = addresses
        self.token = token
        self.refusals = refusals
        self.throttle = throttle or GuessThrottle()

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        problem = self.addresses.problem(scope)
        status, body = 403, "refused: this dashboard only answers its own page"
        if problem is None and self.token is not None:
            given = handshake_token(scope)
            if kind == "http" and given is None:
                given = cookie_token(scope)
            peer = peer_key(scope.get("client"))
            right = False
            if given is not None:
                checked = await self.throttle.checked(peer, lambda: token_ok(self.token, given))
                if checked is None:
                    problem, status = "a token from a peer with too many wrong guesses", 429
                    body = "too many wrong tokens: try again in a few seconds"
                right = bool(checked)
            if problem is not None or right:
                pass
            elif kind == "http":
                problem = "a request without the right token"
                status = 401
                body = "this dashboard needs its token: open the URL it printed (…?token=…)"
            elif given is not None:
                problem = "a websocket with a wrong token"
        if problem is None:
            await self.app(scope, receive, send)
            return
        self.refusals.refuse(problem, f"{scope.get('method', 'websocket')} {scope.get('path')}")
        if kind == "websocket":
            await send({"type": "websocket.close", "code": 1008, "reason": ""})  # a 403
            return
        await send_text(send, status, body)


async def send_text(send: Send, status: int, body: str, *, close: bool = False) -> None:
    headers = [(b"content-type", b"text/plain; charset=utf-8")]
    if close:
        headers.append((b"connection", b"close"))
    data = body.encode()
    headers.append((b"content-length", str(len(data)).encode()))
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": data})
