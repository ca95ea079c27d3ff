"""The ASGI app: the page, its static files, the graph download and the websocket.

starlette: small, typed, with websockets and static files built in, and no
build step for the page (plain HTML/JS/CSS in `static/`).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import secrets
import time
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import ClientDisconnect, Request
from starlette.responses import HTMLResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from cyborg.tools.commands import CommandError
from cyborg.tools.dashboard.drops import DropReplies
from cyborg.tools.dashboard.gate import AUTHENTICATED
from cyborg.tools.dashboard.graph_cache import RateLimitedRender, Renderer
from cyborg.tools.dashboard.guard import (
    TOKEN_COOKIE,
    Addresses,
    Guard,
    JsonRefused,
    RefusalLog,
    handshake_token,
    loads_limited,
    token_ok,
)
from cyborg.tools.dashboard.headers import SecurityHeaders
from cyborg.tools.dashboard.hub import Hub, to_json
from cyborg.tools.dashboard.source import Source
from cyborg.tools.dashboard.throttle import GuessThrottle, peer_key
from cyborg.tools.graph_view import GraphUnavailable

log = logging.getLogger(__name__)
STATIC = Path(__file__).resolve().parent / "static"
MAX_BODY = 64 * 1024
"""A command is a few hundred bytes: a bigger body is refused with 413, unread."""
MAX_WEBSOCKETS = 32
SECRET_META = '<meta name="cyborg-secret" content="">'


class BodyTooLarge(Exception):
    """A body over the limit: refused with 413 before the rest is read."""


class BodyCut(Exception):
    """The client went, or was cut at its body's deadline, before its body was complete."""


async def _read_body(request: Request, limit: int = MAX_BODY) -> bytes:
    length = request.headers.get("content-length")
    if length is not None and (not length.isdigit() or int(length) > limit):
        raise BodyTooLarge
    body = bytearray()
    try:
        async for chunk in request.stream():
            body += chunk
            if len(body) > limit:
                raise BodyTooLarge
    except ClientDisconnect as exc:  # counted where it was cut (`limits.py`), not a traceback
        raise BodyCut from exc
    return bytes(body)


def create_app(
    bridge: Source,
    token: str | None = None,
    *,
    host: str = "127.0.0.1",
    allow_origins: tuple[str, ...] = (),
    secret: str | None = None,
) -> Starlette:
    """The dashboard for `bridge`; with a `token`, every request must carry it.

    `secret` is what a websocket must present: the token when there is one, else a
    per-run secret written into the page (so only the page served here can use it).
    The app is wrapped in `Guard` (Host, Origin, token); the returned app's `state`
    holds the hub, the secret and the refusal counts."""
    hub = Hub(bridge)
    refusals = RefusalLog()
    throttle = GuessThrottle()
    secret = token if token is not None else (secret or secrets.token_urlsafe(18))
    page = (STATIC / "index.html").read_text(encoding="utf-8")
    if SECRET_META not in page:
        raise RuntimeError("index.html lost its cyborg-secret meta tag")
    page = page.replace(SECRET_META, f'<meta name="cyborg-secret" content="{secret}">')

    async def index(request: Request) -> Response:
        response = HTMLResponse(page, headers={"Cache-Control": "no-store"})
        if token is not None:
            response.set_cookie(TOKEN_COOKIE, token, httponly=True, samesite="strict")
        return response

    renderer = Renderer()
    download = RateLimitedRender(bridge.download_svg, renderer)

    async def graph_svg(request: Request) -> Response:
        try:
            svg = await download.get()
        except GraphUnavailable as exc:
            return PlainTextResponse(str(exc), 503)
        return Response(
            svg,
            media_type="image/svg+xml",
            headers={"Content-Disposition": 'attachment; filename="behaviour.svg"'},
        )

    async def behaviour_yaml(request: Request) -> Response:
        """The behaviour the robot runs now, as one self-contained file to keep."""
        from cyborg.behaviour.dump import behaviour_to_text

        behaviour = getattr(bridge, "behaviour", None)
        if behaviour is None:
            return PlainTextResponse("no behaviour loaded", 503)
        return Response(
            behaviour_to_text(behaviour),
            media_type="text/yaml",
            headers={"Content-Disposition": 'attachment; filename="behaviour.yaml"'},
        )

    async def graph_view(request: Request) -> Response:
        """The page's graph with some compound states collapsed (`?collapse=a,b`)."""
        names = [n for n in request.query_params.get("collapse", "").split(",") if n]
        if len(names) > 64:
            return PlainTextResponse("too many states to collapse", 400)
        try:
            svg = await renderer.run(bridge.view_svg, names)
        except ValueError as exc:
            return PlainTextResponse(str(exc), 400)
        except GraphUnavailable as exc:
            return PlainTextResponse(str(exc), 503)
        return Response(svg, media_type="image/svg+xml", headers={"Cache-Control": "no-store"})

    async def snapshot(request: Request) -> Response:
        return Response(to_json(bridge.snapshot()), media_type="application/json")

    async def session(request: Request) -> Response:
        """The websocket secret, for tools that are not the page (`cyborg console`)."""
        return JSONResponse({"secret": secret}, headers={"Cache-Control": "no-store"})

    async def command(request: Request) -> Response:
        kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
        if kind != "application/json":
            refusals.refuse("a command that is not application/json", kind or "no content type")
            return JSONResponse(
                {"ok": False, "error": "commands must be sent as application/json"}, 415
            )
        try:
            body = await _read_body(request)
        except BodyCut:
            return Response(status_code=400)  # nobody is left to read it
        except BodyTooLarge:
            refusals.refuse("a command body over the limit", f"{MAX_BODY} bytes")
            return JSONResponse(
                {"ok": False, "error": f"a command must be at most {MAX_BODY} bytes"},
                413,
                headers={"Connection": "close"},
            )
        try:
            data = loads_limited(body.decode("utf-8"))
            return JSONResponse({"ok": True, "done": bridge.command(data)})
        except (CommandError, ValueError) as exc:
            refusals.refuse("an operator command", str(exc))
            return JSONResponse({"ok": False, "error": str(exc)}, 400)

    async def ws(websocket: WebSocket) -> None:
        given = handshake_token(websocket.scope)
        peer = peer_key(websocket.scope.get("client"))
        if given is not None and not await throttle.checked(peer, lambda: token_ok(secret, given)):
            refusals.refuse("a websocket with a wrong secret")
            await websocket.close(code=1008)  # before accept: a 403
            return
        if len(hub.sessions) >= MAX_WEBSOCKETS:
            refusals.refuse("a websocket over the limit", f"{MAX_WEBSOCKETS} open")
            await websocket.close(code=1013)
            return
        await websocket.accept()
        if given is None and not await _first_message_auth(websocket, secret, refusals, throttle):
            return
        authenticated = websocket.scope.get(AUTHENTICATED)
        if authenticated is not None:  # served by the gate (`gate.py`): no longer pending
            authenticated()
        drops = DropReplies(websocket.send_text)
        session = hub.open(websocket.send_text, drops.on_items)
        sender = asyncio.ensure_future(session.run())
        try:
            while True:
                message = await websocket.receive()
                if message["type"] == "websocket.disconnect":
                    break
                text = message.get("text")
                if text is None:
                    refusals.refuse("a binary websocket message")
                    await websocket.close(code=1003, reason="messages must be JSON text")
                    break
                reply = _handle(bridge, text, refusals)
                drops.expect(text, reply)
                if reply is not None:
                    async with drops.lock:
                        await websocket.send_text(to_json(reply))
        except (WebSocketDisconnect, RuntimeError):
            pass
        except asyncio.CancelledError:
            # the server is stopping (Ctrl-C) and a slow shutdown cancelled this
            # connection: it ends here, not as an "Exception in ASGI application"
            pass
        finally:
            hub.close(session)
            drops.close()
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender

    app = Starlette(
        routes=[
            Route("/", index),
            Route("/graph.svg", graph_svg),
            Route("/graph/view.svg", graph_view),
            Route("/behaviour.yaml", behaviour_yaml),
            Route("/api/snapshot", snapshot),
            Route("/api/session", session),
            Route("/api/command", command, methods=["POST"]),
            WebSocketRoute("/ws", ws),
            Mount("/static", StaticFiles(directory=STATIC), name="static"),
        ]
    )
    app.state.hub = hub
    app.state.ack_times = []
    app.state.secret = secret
    app.state.refusals = refusals
    app.state.throttle = throttle
    app.add_middleware(
        Guard,
        addresses=Addresses(host, allow_origins),
        token=token,
        refusals=refusals,
        throttle=throttle,
    )
    app.add_middleware(SecurityHeaders)  # added last: outermost, so refusals get them too
    return app


async def _first_message_auth(
    websocket: WebSocket, secret: str, refusals: RefusalLog, throttle: GuessThrottle
) -> bool:
    """A websocket that carried no secret in its handshake must send `{"cmd": "auth", "token"}`
    first. The deadline is the gate's, in real seconds (`limits.py`): a socket past it is
    closed, and this wait ends with its disconnect."""
    message = await websocket.receive()
    text = message.get("text") if message.get("type") == "websocket.receive" else None
    try:
        data = loads_limited(text) if text is not None else None
    except ValueError:
        data = None
    given = data.get("token") if isinstance(data, dict) and data.get("cmd") == "auth" else None
    peer = peer_key(websocket.scope.get("client"))
    if isinstance(given, str) and await throttle.checked(peer, lambda: token_ok(secret, given)):
        return True
    refusals.refuse("a websocket without the secret")
    with contextlib.suppress(Exception):
        await websocket.close(code=4401, reason="token required")
    return False


def _handle(bridge: Source, text: str, refusals: RefusalLog | None = None) -> dict[str, Any] | None:
    """A client message: a command (answered with a reply) or an `ack` (for the benchmark)."""
    try:
        data = loads_limited(text)
    except JsonRefused as exc:
        return {"type": "reply", "ok": False, "error": str(exc)}
    request_id = data.get("id") if isinstance(data, dict) else None
    if isinstance(data, dict) and data.get("cmd") == "ack":
        listener = getattr(bridge, "ack_listener", None)
        if listener is not None:
            listener(data, time.time())
        return None
    try:
        return {"type": "reply", "id": request_id, "ok": True, "done": bridge.command(data)}
    except CommandError as exc:
        if refusals is not None:
            refusals.refuse("an operator command", str(exc))
        else:
            log.warning("operator command refused: %s", exc)
        return {"type": "reply", "id": request_id, "ok": False, "error": str(exc)}
