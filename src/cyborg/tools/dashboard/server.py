"""Run the dashboard with uvicorn on the event loop the system already runs.

`serve_embedded` attaches a bridge node to a running embedded system and
serves on its loop, a `VirtualTimeLoop` in simulated mode: real sockets work
there because its selector still polls real file descriptors. uvicorn's
websocket pings are off on virtual (or ROS simulated) time (a ping timeout counted in simulated
seconds would drop healthy connections) and uvicorn does not take over the
signals, so Ctrl+C still stops the caller.
"""

from __future__ import annotations

import asyncio
import ipaddress
import logging
import secrets
from typing import Any

import uvicorn

from cyborg.errors import CyborgError
from cyborg.tools.dashboard.app import MAX_BODY, create_app
from cyborg.tools.dashboard.gate import GatedWebSocketProtocol
from cyborg.tools.dashboard.limits import ConnectionLimits, Limits
from cyborg.tools.dashboard.quiet_log import quiet_server_logs
from cyborg.tools.dashboard.source import Source

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8765
MIN_TOKEN_LENGTH = 16
"""Characters a token needs off loopback: 16 of the URL-safe alphabet are 96 bits."""
ACCEPT_BURST = 64
log = logging.getLogger(__name__)


def runs_on_simulated_time(loop: asyncio.AbstractEventLoop) -> bool:
    """True for a loop whose clock is not the monotonic one: the embedded `VirtualTimeLoop`
    and ROS's `/clock`-driven loop both override `time()`."""
    return type(loop).time is not asyncio.BaseEventLoop.time


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def choose_token(host: str, token: str | None) -> str | None:
    """No token on loopback unless one is given; elsewhere the given one or a new one."""
    return choose_token_saying(host, token)[0]


def choose_token_saying(host: str, token: str | None) -> tuple[str | None, str | None]:
    """`choose_token`, and a sentence for the operator when a given token was replaced.

    Off loopback anyone on the network can guess, so a token shorter than
    `MIN_TOKEN_LENGTH` is replaced by a new one (and the operator told)."""
    if token is not None and not token.strip():
        raise CyborgError("the dashboard token must not be empty")
    if is_loopback(host):
        return token, None
    if token is not None and len(token) >= MIN_TOKEN_LENGTH:
        return token, None
    new = secrets.token_urlsafe(18)
    if token is None:
        return new, None
    return new, (
        f"the given dashboard token is too weak for {host} (under {MIN_TOKEN_LENGTH} "
        "characters): a new one was made, see the URL"
    )


class DashboardServer:
    """The app and its uvicorn server on one loop; `start()` schedules it, `url` says where."""

    def __init__(
        self,
        bridge: Source,
        loop: asyncio.AbstractEventLoop,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        token: str | None = None,
        allow_origins: tuple[str, ...] = (),
        limits: Limits | None = None,
    ) -> None:
        if not 0 <= port <= 65535:
            raise CyborgError(f"port must be in 0..65535, got {port}")
        self.bridge = bridge
        self.loop = loop
        self.host = host
        self.token, self.notice = choose_token_saying(host, token)
        """`notice`: a sentence to show the operator (a weak token replaced), or None."""
        if self.notice is not None:
            log.warning("%s", self.notice)
        try:
            self.app = create_app(bridge, self.token, host=host, allow_origins=allow_origins)
        except ValueError as exc:  # a malformed --allow-origin
            raise CyborgError(str(exc)) from exc
        self.secret: str = self.app.state.secret
        """What a websocket must present: the token, or the per-run secret of the page."""
        self.limits = ConnectionLimits(self.app.state.refusals, limits)
        virtual = runs_on_simulated_time(loop)
        self.config = uvicorn.Config(
            self.app,
            host=host,
            port=port,
            lifespan="off",
            log_level="warning",
            access_log=False,
            http=self.limits.protocol_class(),
            # asyncio accepts up to `backlog` sockets in one go before any of them runs
            # connection_made (where the cap evicts): a small burst keeps the cap real
            backlog=ACCEPT_BURST,
            ws=GatedWebSocketProtocol.bound(self.limits),
            ws_max_size=MAX_BODY,
            ws_max_queue=8,
            h11_max_incomplete_event_size=16 * 1024,
            ws_ping_interval=None if virtual else 20.0,
            ws_ping_timeout=None if virtual else 20.0,
            timeout_keep_alive=3600 if virtual else 5,
        )
        self.server = uvicorn.Server(self.config)
        self.task: asyncio.Task[None] | None = None
        self.port = port

    def start(self) -> asyncio.Task[None]:
        """Schedule serving on the loop (it binds once the loop runs)."""
        if self.task is None:
            node = getattr(self.bridge, "node", None)
            if node is not None:
                # owned by the bridge node: the system's shutdown cancels it with the node
                self.task = node.spawn(self._serve(), name="dashboard")
            else:
                self.task = self.loop.create_task(self._serve(), name="dashboard")
        return self.task

    async def _serve(self) -> None:
        # Server._serve is serve() without its signal capture (see the module docstring)
        self.limits.start(asyncio.get_running_loop())
        quiet_server_logs()
        try:
            await self.server._serve()
        except SystemExit as exc:  # uvicorn exits when it cannot bind
            raise CyborgError(
                f"the dashboard cannot listen on {self.host}:{self.port} (in use, or not allowed)"
            ) from exc
        finally:
            self.limits.stop()

    @property
    def started(self) -> bool:
        return bool(self.server.started)

    async def wait_started(self, timeout: float = 10.0) -> None:
        """Wait (real seconds) until the socket is bound; raise CyborgError if it failed."""
        import time

        deadline = time.monotonic() + timeout
        while not self.server.started:
            if self.task is not None and self.task.done():
                self.task.result()
                raise CyborgError("the dashboard stopped before it started")
            if time.monotonic() > deadline:
                raise CyborgError("the dashboard did not start in time")
            await asyncio.sleep(0.01)
        servers = getattr(self.server, "servers", [])
        if servers and servers[0].sockets:
            self.port = servers[0].sockets[0].getsockname()[1]

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        suffix = f"/?token={self.token}" if self.token else "/"
        return f"http://{host}:{self.port}{suffix}"

    @property
    def public_url(self) -> str:
        """`url` without the token: what may go into a log."""
        return self.url.split("?")[0]

    @property
    def ws_url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"ws://{host}:{self.port}/ws"

    def stop(self) -> None:
        self.server.should_exit = True

    async def aclose(self) -> None:
        self.stop()
        if self.task is not None:
            try:
                await asyncio.wait_for(asyncio.shield(self.task), 5.0)
            except (TimeoutError, asyncio.CancelledError, CyborgError):
                self.task.cancel()
        self.bridge.close()


def serve_embedded(
    launcher: Any,
    host: str = DEFAULT_HOST,
    port: int = DEFAULT_PORT,
    *,
    token: str | None = None,
    behaviour_path: Any = None,
    allow_origins: tuple[str, ...] = (),
    limits: Limits | None = None,
) -> DashboardServer:
    """Attach a bridge node to the embedded system in `launcher` (or `launcher` itself, an
    `EmbeddedSystem`) and schedule the dashboard on its loop. Returns at once; the caller
    keeps running the loop (`system.run_for`, `loop.run_forever`, ...)."""
    from cyborg.tools.attach import BRIDGE_NODE, find_system, make_bridge

    system = find_system(launcher)
    if system is None:
        raise CyborgError("serve_embedded needs an EmbeddedSystem (or a launcher holding one)")
    bridge = make_bridge(system.node(BRIDGE_NODE), launcher, behaviour_path=behaviour_path)
    server = DashboardServer(bridge, system.loop, host, port, token, allow_origins, limits)
    server.start()
    log.info("dashboard on %s", server.public_url)  # never the token
    return server
