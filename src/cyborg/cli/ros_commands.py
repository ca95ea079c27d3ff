"""`cyborg ros ...`: the system on ROS 1 (see docs/ros.md).

- `ros up [--master URI] [--sim-time]`: every module as its own node, a master if none runs.
- `ros node MODULE`: one module of the catalog as a node (what `up` and roslaunch start).
- `ros genmsgs [--check]`: regenerate the cyborg_controller Python types (CI: --check).
- `ros env`: ROS_PACKAGE_PATH and PYTHONPATH for Debian's rostopic/rosmsg/roslaunch.
- `ros scenario A|B|C|D`: a thesis scenario with every module its own process.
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
    add_up_options,
    map_and_fragment_args,
    run_up,
)
from cyborg.errors import CyborgError


def _node_options(parser: argparse.ArgumentParser) -> None:
    add_node_options(parser)
    parser.add_argument(
        "--profile",
        default="default",
        metavar="NAME",
        help="the names the modules answer to: default, or thesis (the robot's original "
        "controller's action servers, spellings and resources; see docs/ros.md)",
    )


def _master_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--master", metavar="URI", help="ROS master (default: $ROS_MASTER_URI or localhost:11311)"
    )
    parser.add_argument(
        "--sim-time", action="store_true", help="use simulated time (/clock, use_sim_time)"
    )


def register(subparsers: Any) -> None:
    ros = subparsers.add_parser("ros", help="run the system on ROS 1 (one process per module)")
    sub = ros.add_subparsers(dest="ros_command", metavar="ROS_COMMAND", required=True)

    up = sub.add_parser("up", help="start every module as its own ROS node; Ctrl-C stops all")
    _master_options(up)
    add_up_options(up)
    _node_options(up)
    up.set_defaults(func=_up)

    node = sub.add_parser("node", help="run one module of the catalog as a ROS node")
    add_module_argument(node)
    _master_options(node)
    _node_options(node)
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

    scen = sub.add_parser(
        "scenario", help="run a thesis scenario (A-D) with every module its own ROS process"
    )
    scen.add_argument("name", metavar="A|B|C|D")
    scen.add_argument("--master", metavar="URI", help="ROS master (started when none runs)")
    scen.add_argument("--speed", type=float, default=10.0, help="simulated seconds per second")
    scen.add_argument("--seed", type=int, default=0)
    scen.add_argument("--json", action="store_true", help="one JSON document on stdout")
    scen.set_defaults(func=_scenario)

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


def _up(args: argparse.Namespace) -> int:
    from cyborg.launch.ros1 import Ros1Middleware

    return run_up(args, lambda: Ros1Middleware(args.master), _node_args)


def _node(args: argparse.Namespace) -> int:
    from cyborg.launch.module_runner import make_config, run_module
    from cyborg.launch.ros1 import process_opener

    return run_module(
        args.module,
        make_config(args.behaviour, args.map, args.seed, args.add, profile=args.profile),
        process_opener(args.master, True if args.sim_time else None),
    )


def _genmsgs(args: argparse.Namespace) -> int:
    from cyborg.ros1build.genmsgs import GenerationError, check, generate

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
    from cyborg.launch.ros1 import overlay_dir
    from cyborg.ros1build.overlay import build_overlay, package_path, python_path

    overlay = build_overlay(overlay_dir())
    print(f"export ROS_PACKAGE_PATH={shlex.quote(package_path(overlay))}")
    print(f"export PYTHONPATH={shlex.quote(python_path(overlay))}")
    return 0


def _scenario(args: argparse.Namespace) -> int:
    import logging

    from cyborg.cli.scenario_command import report
    from cyborg.scenarios.processes import run_scenario_ros

    if not getattr(args, "verbose", 0):
        logging.getLogger("cyborg").setLevel(logging.ERROR)
        logging.getLogger("rospy").setLevel(logging.ERROR)
    result = run_scenario_ros(args.name, seed=args.seed, speed=args.speed, master_uri=args.master)
    return report(result, args.json, " over ROS")


def _clock(args: argparse.Namespace) -> int:
    from cyborg.launch.ros1_clock import run_clock

    if not args.speed >= 0:
        raise CyborgError(f"--speed must not be negative, got {args.speed}")
    run_clock(time.time() if args.start is None else args.start, args.speed)
    return 0
