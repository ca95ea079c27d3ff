"""`cyborg scenario A|B|C|D [--json] [--seed N] [--middleware embedded|ros1|ros2]`: run one
of the thesis's scenarios, in this process or with every module its own process.

Prints the trace and the verdict; exit status 0 only when the observed
transitions contain the expected sequence and every check held.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import TYPE_CHECKING, Any

from cyborg.cli.demo_view import format_record
from cyborg.cli.middleware_options import add_middleware_options, chosen_middleware
from cyborg.errors import CyborgError
from cyborg.scenarios.definitions import SCENARIOS

if TYPE_CHECKING:
    from cyborg.cli.record_log import RecordLog


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "scenario",
        help="run a scenario (the thesis's A-D, or a listening one such as STOP) and check it",
        description="Run a scenario of the thesis on simulated time. "
        + " ".join(f"{s.name}: {s.title}." for s in SCENARIOS.values()),
    )
    parser.add_argument(
        "name", metavar="NAME", help=f"which scenario: {', '.join(SCENARIOS)} (any case)"
    )
    parser.add_argument("--json", action="store_true", help="one JSON document on stdout")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    add_middleware_options(parser, default="embedded, in this process; over ROS 1 or 2 "
                           "every module is its own process")  # fmt: skip
    parser.add_argument(
        "--compose",
        nargs="?",
        const="",
        metavar="GROUPS",
        help="with --ros2: the modules as nodes in one process, or in the processes named "
        "as for `cyborg ros2 up --compose`",
    )
    parser.add_argument(
        "--speed",
        type=float,
        help="with --ros/--ros2: simulated seconds per wall second (default 10)",
    )
    parser.add_argument(
        "--log", metavar="FILE", help="write every record as JSON lines to FILE (cyborg replay)"
    )
    parser.add_argument(
        "--force", action="store_true", help="let --log replace a file that is not an earlier log"
    )
    parser.set_defaults(func=run_scenario_command)


def run_scenario_command(args: argparse.Namespace) -> int:
    from cyborg.scenarios.runner import run_scenario, scenario

    spec = scenario(args.name)  # a CyborgError for an unknown name
    middleware = chosen_middleware(args) or "embedded"
    if args.speed is not None and middleware == "embedded":
        raise CyborgError("--speed is for --ros/--ros2 (the embedded run paces itself)")
    if args.compose is not None and middleware != "ros2":
        raise CyborgError("--compose is for --ros2 (rospy runs one node per process)")
    if not getattr(args, "verbose", 0):
        logging.getLogger("cyborg").setLevel(logging.ERROR)
        logging.getLogger("rospy").setLevel(logging.ERROR)
    speed = 10.0 if args.speed is None else args.speed
    log = _open_log(args)
    record = log.write if log is not None else None

    try:
        if middleware == "embedded":
            result = run_scenario(spec.name, seed=args.seed, record=record)
        else:
            result = _over_processes(args, spec.name, middleware, speed, record)
    finally:
        if log is not None:
            log.close()
    where = {"embedded": "", "ros1": " over ROS", "ros2": " over ROS 2"}[middleware]
    if args.compose is not None:
        where += " (composed)"
    return report(result, args.json, where)


def _over_processes(
    args: argparse.Namespace, name: str, middleware: str, speed: float, record: Any
) -> Any:
    """The scenario with every module its own process over `middleware`."""
    from cyborg.launch.middlewares import process_middleware
    from cyborg.scenarios.processes import run_scenario_processes

    if middleware == "ros2":
        from cyborg.cli.ros2_system_commands import in_ros2_env

        in_ros2_env()
    over = process_middleware(middleware, master=args.master, domain_id=args.domain_id)
    return run_scenario_processes(name, over, args.seed, speed, record, args.compose)


def _open_log(args: argparse.Namespace) -> RecordLog | None:
    if getattr(args, "log", None) is None:
        return None
    from cyborg.cli.output_files import in_use, open_log
    from cyborg.home import home_dir

    protected = in_use(home_dir(create=False), None, [])
    return open_log(args.log, force=getattr(args, "force", False), protected=protected)


def report(result: Any, as_json: bool, where: str = "") -> int:
    """Print a ScenarioResult (trace, verdict) or its JSON; the exit status."""
    if as_json:
        json.dump(result.to_json(), sys.stdout)
        sys.stdout.write("\n")
        return 0 if result.passed else 1
    print(f"scenario {result.name}{where}: {result.title}")
    for record in result.trace:
        line = format_record(record)
        if line is not None:
            print("  " + line)
    print(f"expected transitions found in order: {result.found} of {len(result.expected)}")
    if result.found < len(result.expected):
        source, event, target = result.expected[result.found]
        print(f"  first one missing: {source} --{event}--> {target}")
    for check in result.checks:
        print(f"  [{'ok' if check.passed else 'FAILED'}] {check.name}")
    verdict = "PASSED" if result.passed else "FAILED"
    print(
        f"{verdict} in {result.wall_seconds:.1f} s ({result.sim_seconds:.0f} s simulated, "
        f"seed {result.seed})"
    )
    return 0 if result.passed else 1
