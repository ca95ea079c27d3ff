"""`cyborg dashboard` and `cyborg console`: the operator tools.

`cyborg dashboard` serves the web dashboard. With `--ros2` it runs the bridge as
the ROS 2 node `cyborg_dashboard` (see docs/ros2-machines.md); with `ROS_MASTER_URI`
set, as the ROS node `cyborg_dashboard`; with neither, on the system `cyborg ros up`
or `ros2 up` runs on this machine (its run file, `cyborg.cli.attach_target`);
without one, it starts the embedded demo system in-process, paced at `--speed`
simulated seconds per wall second, and serves it. `cyborg console` attaches to a
running dashboard's websocket (`cyborg demo --dashboard`, `cyborg dashboard`): the
one that announced itself in its run file, unless `--url` names one.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import signal
import sys
from pathlib import Path

from cyborg.cli.ros2_distro import add_distro_option
from cyborg.errors import CyborgError
from cyborg.launch import run_file
from cyborg.tools.dashboard.server import DEFAULT_HOST, DEFAULT_PORT, DashboardServer
from cyborg.tools.token_source import TOKEN_ENV, console_hint, given_token

DEFAULT_URL = f"ws://{DEFAULT_HOST}:{DEFAULT_PORT}/ws"


def register(subparsers: argparse._SubParsersAction) -> None:
    dash = subparsers.add_parser(
        "dashboard",
        help="serve the live web dashboard",
        description="Serve the live web dashboard: on the ROS system `cyborg ros up` or "
        "`cyborg ros2 up` runs on this machine (or the one ROS_MASTER_URI or --ros2 names), "
        "else on the embedded demo system run in this process.",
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
    dash.add_argument(
        "--ros2",
        action="store_true",
        help="attach to a ROS 2 system: the bridge runs as the ROS 2 node cyborg_dashboard "
        "(in the env `cyborg ros2 setup` makes)",
    )
    dash.add_argument(
        "--domain-id",
        type=int,
        metavar="N",
        help="with --ros2: ROS_DOMAIN_ID (default: the environment's)",
    )
    add_distro_option(dash)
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
    if args.domain_id is not None and not args.ros2:
        raise CyborgError("--domain-id is for ROS 2: give --ros2 too")
    from cyborg.cli.attach_target import find_target

    target = find_target(args.ros2, args.domain_id)
    if target.middleware == "ros2":
        args.domain_id = target.domain_id
        return _dashboard_on_ros2(args, target.found)
    if target.middleware == "ros1":
        return _dashboard_on_ros(args, target.found)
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


def _dashboard_on_ros(args: argparse.Namespace, found: str) -> int:
    """The bridge as its own ROS node `cyborg_dashboard`, serving on that node's loop."""
    _say(found)
    from cyborg.middleware.ros.node import RosProcess, RosUnavailable
    from cyborg.tools.attach import BRIDGE_NODE, make_bridge
    from cyborg.tools.dashboard import DashboardServer

    try:
        process = RosProcess(BRIDGE_NODE)
    except RosUnavailable as exc:
        raise CyborgError(f"ROS_MASTER_URI is set, but: {exc}") from exc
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


def _dashboard_on_ros2(args: argparse.Namespace, found: str) -> int:
    """The bridge as its own ROS 2 node `cyborg_dashboard`, serving on that node's loop;
    re-run with the ROS 2 env's interpreter when this one has no rclpy."""
    from cyborg.cli.ros2_system_commands import in_ros2_env

    if args.domain_id is not None and not 0 <= args.domain_id <= 232:
        raise CyborgError(f"--domain-id must be 0-232, got {args.domain_id}")
    in_ros2_env()
    _say(found)
    from cyborg.middleware.ros2.node import Ros2Process, Ros2Unavailable
    from cyborg.tools.attach import BRIDGE_NODE, make_bridge
    from cyborg.tools.dashboard import DashboardServer

    try:
        process = Ros2Process(BRIDGE_NODE, domain_id=args.domain_id)
    except Ros2Unavailable as exc:
        raise CyborgError(f"--ros2: {exc}") from exc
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


def _say(found: str) -> None:
    """How the system was found (see cyborg.cli.attach_target), when it was not named."""
    if found:
        print(f"cyborg: {found}", file=sys.stderr, flush=True)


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
