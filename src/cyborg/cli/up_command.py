"""`cyborg up --ros|--ros2`: the whole system, every module its own process (on ROS 2
also composed into few), until Ctrl-C.

The same command on either middleware, with the middleware options every command that
runs or attaches to a system takes (`--middleware`, `--master`, `--domain-id`,
`--distro`). `cyborg ros up` and `cyborg ros2 up` are this command with the middleware
already named, so both spellings take the same options and run the same code. Embedded
has no `up`: its system is one process, which `cyborg demo` and `cyborg scenario` run.
"""

from __future__ import annotations

import argparse
from typing import Any

from cyborg.cli.launch_options import add_compose_option, add_node_options, add_up_options
from cyborg.cli.middleware_options import add_middleware_options, check_belongs, chosen_middleware
from cyborg.errors import CyborgError

MIDDLEWARES = ("ros1", "ros2")
"""What `up` can start: the middlewares whose system is many processes."""


def add_profile_option(parser: argparse.ArgumentParser) -> None:
    """`--profile NAME` (ROS 1): the names the modules answer to."""
    parser.add_argument(
        "--profile",
        default="default",
        metavar="NAME",
        help="with ROS 1: the names the modules answer to: default, or thesis (the robot's "
        "original controller's action servers, spellings and resources; see docs/ros.md)",
    )


def add_base_option(parser: argparse.ArgumentParser) -> None:
    """`--base rosarnl|nav2` (ROS 2): which base navigation drives."""
    parser.add_argument(
        "--base",
        choices=("rosarnl", "nav2"),
        default="rosarnl",
        help="with ROS 2: the base navigation drives: rosarnl (the simulated Pioneer, "
        "started by up) or nav2 (a running Nav2: /navigate_to_pose, /map, /amcl_pose; up "
        "leaves the simulated base out)",
    )


def add_sim_time_option(parser: argparse.ArgumentParser) -> None:
    """`--sim-time`: every node follows a simulated /clock that `up` starts."""
    parser.add_argument(
        "--sim-time", action="store_true", help="use simulated time (/clock, use_sim_time)"
    )


def add_up_command_options(parser: argparse.ArgumentParser, middleware: str | None) -> None:
    """The options of `up`: for one middleware (`ros up`, `ros2 up`: `middleware` names
    it) or for either (`cyborg up`: None, the middleware options choose)."""
    if middleware is None:
        add_middleware_options(parser, MIDDLEWARES, default="none: give --ros or --ros2")
    add_sim_time_option(parser)
    add_up_options(parser)
    add_node_options(parser)
    if middleware in (None, "ros1"):
        add_profile_option(parser)
    if middleware in (None, "ros2"):
        add_compose_option(parser)
        add_base_option(parser)
    if middleware is not None:
        parser.set_defaults(middleware=middleware)
    parser.set_defaults(func=run_up_command)


def register(subparsers: Any) -> None:
    up = subparsers.add_parser(
        "up",
        help="start the whole system on ROS 1 or ROS 2, every module its own process "
        "(or composed on ROS 2); Ctrl-C stops all",
        description=__doc__.split("\n\n")[0] if __doc__ else None,
    )
    add_up_command_options(up, None)


def run_up_command(args: argparse.Namespace) -> int:
    """Check that every option given belongs to the middleware chosen, then start it."""
    chosen = chosen_middleware(args)
    if chosen is None:
        raise CyborgError(
            "cyborg up starts the system as processes: give --ros (ROS 1) or --ros2 "
            "(ROS 2); `cyborg demo` runs it embedded, in one process"
        )
    check_belongs(
        chosen,
        [
            ("--profile", getattr(args, "profile", "default"), "default", "ros1"),
            ("--compose", getattr(args, "compose", None), None, "ros2"),
            ("--base", getattr(args, "base", "rosarnl"), "rosarnl", "ros2"),
        ],
    )
    if chosen == "ros1":
        from cyborg.cli.ros_commands import up_ros1

        return up_ros1(args)
    from cyborg.cli.ros2_system_commands import up_ros2

    return up_ros2(args)
