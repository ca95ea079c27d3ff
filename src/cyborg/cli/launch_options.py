"""`cyborg ros up|node` and `cyborg ros2 up|node`: what the two middlewares' commands share.

`up` runs every module as its own process until Ctrl-C, `node` one module; both
take the same node options. `up` on either middleware checks `--speed` and
`--start` the same way, starts one `ProcessLauncher` over it and stops every
child on the way out; only the middleware and the node arguments differ.
"""

from __future__ import annotations

import argparse
import datetime as dt
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg.cli.plugin_options import add_fragment_option
from cyborg.errors import CyborgError


def add_node_options(parser: argparse.ArgumentParser) -> None:
    """`--behaviour`, `--add`, `--map` and `--seed`: what every node of the system is given."""
    parser.add_argument("--behaviour", metavar="FILE", help="behaviour file (default: built in)")
    add_fragment_option(parser)
    parser.add_argument(
        "--map", metavar="FILE", help="map of the simulated base: ARNL .map or map_server .yaml"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the nodes' random generators")


def add_module_argument(node: argparse.ArgumentParser, *, groups: bool = False) -> None:
    """The `node` command's MODULE (on ROS 2 also a group, `a,b`: one process, a node each)."""
    more = "; several as A,B: one process, a node each" if groups else ""
    node.add_argument(
        "module",
        help=f"module name, e.g. controller, idle, base; or your own as NODE=TARGET{more}",
    )


def add_compose_option(parser: argparse.ArgumentParser) -> None:
    """`--compose [GROUPS]`: the modules as nodes in few processes (ROS 2)."""
    parser.add_argument(
        "--compose",
        nargs="?",
        const="",
        metavar="GROUPS",
        help="run the modules as nodes in few processes: alone, all in one; or name "
        "processes, ',' between processes, '+' joining modules (controller,emotion+motivator"
        "+speech); the modules not named share one more process",
    )


def add_up_options(up: argparse.ArgumentParser) -> None:
    """`--speed`, `--start`, `--modules` and `--plugin` of an `up` command."""
    up.add_argument("--speed", type=float, default=1.0, help="simulated seconds per second")
    up.add_argument("--start", metavar="ISO", help="simulated start time, e.g. 2026-12-14T15:29")
    up.add_argument("--modules", metavar="A,B", help="only these modules (default: all)")
    up.add_argument(
        "--plugin",
        metavar="NODE=TARGET",
        action="append",
        default=[],
        help="also start your module as node NODE: TARGET is package.module:function or "
        "file.py:function, called with the node (repeatable)",
    )


def map_and_fragment_args(args: argparse.Namespace) -> list[str]:
    """The node arguments naming `--map` (checked first) and every `--add` fragment."""
    out: list[str] = []
    if args.map:
        from cyborg.maps.map_files import checked_map_path

        out += ["--map", str(checked_map_path(args.map))]
    for fragment in args.add:
        out += ["--add", str(Path(fragment).resolve())]
    return out


def run_up(
    args: argparse.Namespace,
    middleware: Callable[[], Any],
    node_args: Callable[[argparse.Namespace], list[str]],
) -> int:
    """Check the options, then run the launcher over `middleware()` until it ends."""
    from cyborg.launch.processes import ProcessLauncher

    if not args.speed > 0:
        raise CyborgError(f"--speed must be positive, got {args.speed}")
    start = None
    if args.start:
        try:
            start = dt.datetime.fromisoformat(args.start).timestamp()
        except ValueError as exc:
            raise CyborgError(f"--start: not an ISO date and time: {args.start!r}") from exc
    modules = [m.strip() for m in args.modules.split(",") if m.strip()] if args.modules else None
    launcher = ProcessLauncher(
        middleware(),
        sim_time=args.sim_time,
        speed=args.speed,
        start_time=start,
        modules=modules,
        node_args=node_args(args),
        plugins=args.plugin,
        compose=getattr(args, "compose", None),
        report_ready=True,
    )
    from cyborg.launch import run_file

    try:
        launcher.start()
        with run_file.announced(run_file.SYSTEM, launcher.middleware.run_info) as path:
            nodes, processes = len(launcher.node_names), len(launcher.children)
            if launcher.groups is None:
                print(f"cyborg: {nodes} nodes on {launcher.address}; Ctrl-C stops them")
            else:
                where = f"{processes} process{'es' if processes != 1 else ''}"
                print(f"cyborg: {nodes} nodes in {where} on {launcher.address}; Ctrl-C stops them")
            print(f"cyborg: record, dashboard and console find this system through {path}")
            sys.stdout.flush()
            launcher.wait()
    finally:
        launcher.stop()
    return 0
