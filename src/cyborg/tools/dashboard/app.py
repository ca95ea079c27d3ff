"""The ASGI app: the page, its static files, the graph download and the websocket.

starlette: small, typed, with websockets and static files built in, and no
build step for the page (plain HTML/JS/CSS in `static/`).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import secrets
import time
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from cyborg.tools.bridge import Bridge
from cyborg.tools.commands import CommandError
from cyborg.tools.dashboard.hub import Hub, to_json
from cyborg.tools.graph_view import GraphUnavailable

STATIC = Path(__file__).resolve().parent / "static"
TOKEN_COOKIE = "cyborg_dashboard_token"


def _token_ok(expected: str | None, given: str | None) -> bool:
    if expected is None:
        return True
    return given is not None and secrets.compare_digest(given.encode(), expected.encode())


def _given_token(conn: Request | WebSocket) -> str | None:
    token = conn.query_params.get("token")
    if token is None:
        auth = conn.headers.get("authorization", "")
        if auth.lower().startswith("bearer "):
            token = auth[7:].strip()
    return token or conn.cookies.get(TOKEN_COOKIE)


def create_app(bridge: Bridge, token: str | None = None) -> Starlette:
    """The dashboard for `bridge`; with a `token`, every request must carry it."""
    hub = Hub(bridge)

    def denied() -> Response:
        return PlainTextResponse(
            "this dashboard needs its token: open the URL it printed (…?token=…)", 401
        )

    async def index(request: Request) -> Response:
        if not _token_ok(token, _given_token(request)):
            return denied()
        response = FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})
        if token is not None:
            response.set_cookie(TOKEN_COOKIE, token, httponly=True, samesite="strict")
        return response

    async def graph_svg(request: Request) -> Response:
        if not _token_ok(token, _given_token(request)):
            return denied()
        try:
            svg = await asyncio.get_running_loop().run_in_executor(None, bridge.download_svg)
        except GraphUnavailable as exc:
            return PlainTextResponse(str(exc), 503)
        return Response(
            svg,
            media_type="image/svg+xml",
            headers={"Content-Disposition": 'attachment; filename="behaviour.svg"'},
        )

    async def snapshot(request: Request) -> Response:
        if not _token_ok(token, _given_token(request)):
            return denied()
        return Response(to_json(bridge.snapshot()), media_type="application/json")

    async def command(request: Request) -> Response:
        if not _token_ok(token, _given_token(request)):
            return denied()
        try:
            data = await request.json()
            return JSONResponse({"ok": True, "done": bridge.command(data)})
        except (CommandError, ValueError) as exc:
            return JSONResponse({"ok": False, "error": str(exc)}, 400)

    async def ws(websocket: WebSocket) -> None:
        if not _token_ok(token, _given_token(websocket)):
            await websocket.close(code=4401, reason="token required")
            return
        await websocket.accept()
        session = hub.open(websocket.send_text)
        sender = asyncio.ensure_future(session.run())
        try:
            while True:
                text = await websocket.receive_text()
                reply = _handle(bridge, text)
                if reply is not None:
                    await websocket.send_text(to_json(reply))
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            hub.close(session)
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender

    app = Starlette(
        routes=[
            Route("/", index),
            Route("/graph.svg", graph_svg),
            Route("/api/snapshot", snapshot),
            Route("/api/command", command, methods=["POST"]),
            WebSocketRoute("/ws", ws),
            Mount("/static", StaticFiles(directory=STATIC), name="static"),
        ]
    )
    app.state.hub = hub
    app.state.ack_times = []
    return app


def _handle(bridge: Bridge, text: str) -> dict[str, Any] | None:
    """A client message: a command (answered with a reply) or an `ack` (for the benchmark)."""
    try:
        data = json.loads(text)
    except ValueError:
        return {"type": "reply", "ok": False, "error": "a message must be JSON"}
    request_id = data.get("id") if isinstance(data, dict) else None
    if isinstance(data, dict) and data.get("cmd") == "ack":
        listener = getattr(bridge, "ack_listener", None)
        if listener is not None:
            listener(data, time.time())
        return None
    try:
        return {"type": "reply", "id": request_id, "ok": True, "done": bridge.command(data)}
    except CommandError as exc:
        bridge.node.log.warning("operator command refused: %s", exc)
        return {"type": "reply", "id": request_id, "ok": False, "error": str(exc)}
