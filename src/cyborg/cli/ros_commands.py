"""`cyborg ros ...`: the system on ROS 1 (see docs/ros.md).

- `ros up [--master URI] [--sim-time]`: every module as its own node, a master if none
  runs (`cyborg up --ros`, the same command: `cyborg.cli.up_command`).
- `ros node MODULE`: one module of the catalog as a node (what `up` and roslaunch start).
- `ros genmsgs [--check]`: regenerate the cyborg_controller Python types (CI: --check).
- `ros env`: ROS_PACKAGE_PATH and PYTHONPATH for Debian's rostopic/rosmsg/roslaunch.
- `ros clock`: the simulated clock `up --sim-time` runs.
"""

from __future__ import annotations

import argparse
import shlex
import time
from typing import Any

from cyborg.cli.launch_options import (
    add_module_argument,
    add_node_options,
    map_and_fragment_args,
    run_up,
)
from cyborg.cli.up_command import add_profile_option, add_sim_time_option, add_up_command_options
from cyborg.errors import CyborgError


def _master_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--master", metavar="URI", help="ROS master (default: $ROS_MASTER_URI or localhost:11311)"
    )


def register(subparsers: Any) -> None:
    ros = subparsers.add_parser("ros", help="run the system on ROS 1 (one process per module)")
    sub = ros.add_subparsers(dest="ros_command", metavar="ROS_COMMAND", required=True)

    up = sub.add_parser(
        "up", help="start every module as its own ROS node (= cyborg up --ros); Ctrl-C stops all"
    )
    _master_option(up)
    add_up_command_options(up, "ros1")

    node = sub.add_parser("node", help="run one module of the catalog as a ROS node")
    add_module_argument(node)
    _master_option(node)
    add_sim_time_option(node)
    add_node_options(node)
    add_profile_option(node)
    node.set_defaults(func=_node)

    gen = sub.add_parser("genmsgs", help="generate the cyborg_controller Python message types")
    gen.add_argument("--check", action="store_true", help="fail if the committed files are stale")
    gen.set_defaults(func=_genmsgs)

    env = sub.add_parser(
        "env",
        help="print the exports with which rostopic, rosservice, rosmsg and roslaunch find "
        'the project\'s packages and types (eval "$(cyborg ros env)")',
    )
    env.set_defaults(func=_env)

    clock = sub.add_parser("clock", help="publish a simulated /clock")
    clock.add_argument("--speed", type=float, default=1.0, help="0: held until set_speed")
    clock.add_argument("--start", type=float, help="start, seconds since the epoch (default now)")
    clock.set_defaults(func=_clock)


def _node_args(args: argparse.Namespace) -> list[str]:
    from cyborg.launch.profiles import get_profile

    get_profile(args.profile)  # one line naming the known ones, before anything starts
    out = ["--seed", str(args.seed), "--profile", args.profile]
    if args.behaviour:
        out += ["--behaviour", args.behaviour]
    return out + map_and_fragment_args(args)


def up_ros1(args: argparse.Namespace) -> int:
    """`cyborg up --ros`: every module its own ROS 1 node, a master if none runs."""
    from cyborg.middleware.ros1.system import Ros1Middleware

    return run_up(args, lambda: Ros1Middleware(args.master), _node_args)


def _node(args: argparse.Namespace) -> int:
    from cyborg.launch.module_runner import make_config, run_module
    from cyborg.middleware.ros1.system import process_opener

    return run_module(
        args.module,
        make_config(args.behaviour, args.map, args.seed, args.add, profile=args.profile),
        process_opener(args.master, True if args.sim_time else None),
    )


def _genmsgs(args: argparse.Namespace) -> int:
    from cyborg.middleware.ros1.build.genmsgs import GenerationError, check, generate

    try:
        paths = check() if args.check else generate()
    except GenerationError as exc:
        raise CyborgError(str(exc)) from exc
    for path in paths:
        print(f"{'out of date' if args.check else 'wrote'}: {path}")
    if args.check and paths:
        raise CyborgError(f"{len(paths)} generated file(s) out of date: run `cyborg ros genmsgs`")
    return 0


def _env(args: argparse.Namespace) -> int:
    from cyborg.middleware.ros1.build.overlay import build_overlay, package_path, python_path
    from cyborg.middleware.ros1.system import overlay_dir

    overlay = build_overlay(overlay_dir())
    print(f"export ROS_PACKAGE_PATH={shlex.quote(package_path(overlay))}")
    print(f"export PYTHONPATH={shlex.quote(python_path(overlay))}")
    return 0


def _clock(args: argparse.Namespace) -> int:
    from cyborg.middleware.ros1.sim_clock import run_clock

    if not args.speed >= 0:
        raise CyborgError(f"--speed must not be negative, got {args.speed}")
    run_clock(time.time() if args.start is None else args.start, args.speed)
    return 0
