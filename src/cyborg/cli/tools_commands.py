"""`cyborg dashboard` and `cyborg console`: the operator tools.

`cyborg dashboard` serves the web dashboard. Attached to a ROS system (the one
`--ros`/`--ros2` names, or ROS_MASTER_URI, or the one `cyborg ros up` or `ros2 up` runs
on this machine: `cyborg.cli.attach_target`) it runs the bridge as that system's node
`cyborg_dashboard` (see docs/ros2-machines.md); with `--middleware embedded`, or
when no system runs, it starts the embedded demo system in-process, paced at `--speed`
simulated seconds per wall second, and serves it. `cyborg console` attaches to a
running dashboard's websocket (`cyborg demo --dashboard`, `cyborg dashboard`): the
one that announced itself in its run file, unless `--url` names one.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import signal
from pathlib import Path
from typing import TYPE_CHECKING

from cyborg.cli.middleware_options import add_middleware_options, chosen_middleware
from cyborg.errors import CyborgError
from cyborg.launch import run_file
from cyborg.tools.dashboard.server import DEFAULT_HOST, DEFAULT_PORT, DashboardServer
from cyborg.tools.token_source import TOKEN_ENV, console_hint, given_token

if TYPE_CHECKING:
    from cyborg.cli.attach_target import Target

DEFAULT_URL = f"ws://{DEFAULT_HOST}:{DEFAULT_PORT}/ws"


def register(subparsers: argparse._SubParsersAction) -> None:
    dash = subparsers.add_parser(
        "dashboard",
        help="serve the live web dashboard",
        description="Serve the live web dashboard: on the ROS system `cyborg ros up` or "
        "`cyborg ros2 up` runs on this machine (or the one ROS_MASTER_URI, --ros or --ros2 "
        "names), else on the embedded demo system run in this process.",
    )
    dash.add_argument(
        "--host",
        default=DEFAULT_HOST,
        help=f"address to bind (default {DEFAULT_HOST}; any other address requires a token)",
    )
    dash.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"default {DEFAULT_PORT}")
    dash.add_argument(
        "--token",
        help=f"access token (default: ${TOKEN_ENV}, else none on loopback and a new one "
        "elsewhere); visible in ps: prefer the variable",
    )
    dash.add_argument("--behaviour", type=Path, help="behaviour file (default: the shipped one)")
    dash.add_argument(
        "--allow-origin",
        metavar="NAME",
        action="append",
        default=[],
        help="another name the page may be reached by (host, host:port or origin; repeatable)",
    )
    dash.add_argument(
        "--speed",
        type=float,
        default=1.0,
        help="simulated seconds per wall second of the embedded demo (default 1)",
    )
    add_middleware_options(dash, default="the ROS system running on this machine, else embedded")
    dash.set_defaults(func=run_dashboard)

    console = subparsers.add_parser(
        "console",
        help="terminal command tool attached to a running dashboard",
        description="The command tool: states, emotion, event log and controls, attached "
        "to a running system through the dashboard's websocket.",
    )
    console.add_argument(
        "--url",
        help="websocket (default: the dashboard running on this machine, as its run file "
        f"says, else {DEFAULT_URL})",
    )
    console.add_argument(
        "--token",
        help=f"the dashboard's token, if it has one (default: ${TOKEN_ENV}, else the running "
        "dashboard's run file); visible in ps: prefer the variable",
    )
    console.set_defaults(func=run_console)


def run_console(args: argparse.Namespace) -> int:
    from cyborg.tools.console.app import ConsoleApp

    url, token = args.url, given_token(args.token)
    if url is None:
        url, token = _running_dashboard(token)
    if not str(url).startswith(("ws://", "wss://")):
        raise CyborgError(f"--url must be a ws:// or wss:// address, got '{url}'")
    ConsoleApp(url, token).run()
    return 0


def _running_dashboard(token: str | None) -> tuple[str, str | None]:
    """(websocket, token) of the dashboard that announced itself on this machine, saying so;
    else the default address."""
    entry = run_file.read(run_file.DASHBOARD)
    url = entry.get_str("ws_url") if entry is not None else None
    if entry is None or url is None:
        return DEFAULT_URL, token
    print(f"cyborg: attaching to the dashboard at {url} (from {entry.path}, pid {entry.pid})")
    return url, token if token is not None else entry.get_str("token")


def run_dashboard(args: argparse.Namespace) -> int:
    if not 0 <= args.port <= 65535:
        raise CyborgError(f"--port must be in 0..65535, got {args.port}")
    if not args.speed > 0:
        raise CyborgError(f"--speed must be positive, got {args.speed}")
    if args.behaviour is not None and not args.behaviour.is_file():
        raise CyborgError(f"no behaviour file at '{args.behaviour}'")
    from cyborg.cli.attach_target import find_target

    target = find_target(chosen_middleware(args), args.domain_id, args.master)
    if target.middleware is not None:
        return _dashboard_attached(args, target)
    from cyborg.launch.config import SystemConfig
    from cyborg.launch.embedded import EmbeddedLauncher
    from cyborg.tools.dashboard import serve_embedded

    config = SystemConfig(behaviour_path=args.behaviour)
    token = given_token(args.token)
    launcher = EmbeddedLauncher(config, speed=args.speed)
    try:
        server = serve_embedded(
            launcher, args.host, args.port, token=token, allow_origins=tuple(args.allow_origin)
        )
        launcher.system.run(_serve(server))
    except KeyboardInterrupt:
        return 0
    finally:
        run_file.remove(run_file.DASHBOARD)
        launcher.shutdown()
    return 0


def _dashboard_attached(args: argparse.Namespace, target: Target) -> int:
    """The bridge as its own node `cyborg_dashboard` of `target`'s system, serving on that
    node's loop."""
    from cyborg.cli.attach_target import attach
    from cyborg.tools.attach import BRIDGE_NODE, make_bridge

    process = attach(target, BRIDGE_NODE)
    try:
        bridge = make_bridge(process.node, behaviour_path=args.behaviour)
        server = DashboardServer(
            bridge,
            process.loop,
            args.host,
            args.port,
            given_token(args.token),
            tuple(args.allow_origin),
        )
        server.start()
        process.run(_announce(server))
        process.run_forever()
    finally:
        run_file.remove(run_file.DASHBOARD)
        process.shutdown()
    return 0


async def _announce(server: DashboardServer) -> None:
    """Print the page's address and the console's command, and write the dashboard's run
    file, from which `cyborg console` finds it (the caller removes it at the end)."""
    await server.wait_started()
    run_file.write(run_file.DASHBOARD, {"ws_url": server.ws_url, "token": server.token})
    console = console_hint(server.ws_url, server.token)
    print(f"dashboard: {server.url}  (console: {console})", flush=True)


async def _serve(server: DashboardServer) -> None:
    await _announce(server)
    assert server.task is not None
    # Ctrl+C stops uvicorn in order (it closes the websockets); Python's own handler would
    # raise in a connection's task and uvicorn would print its traceback
    loop = asyncio.get_running_loop()
    with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):
        loop.add_signal_handler(signal.SIGINT, server.stop)
    try:
        await server.task
    finally:
        with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):
            loop.remove_signal_handler(signal.SIGINT)
