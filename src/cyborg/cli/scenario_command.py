"""`cyborg scenario A|B|C|D [--json] [--seed N]`: run one of the thesis's scenarios.

Prints the trace and the verdict; exit status 0 only when the observed
transitions contain the expected sequence and every check held.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import Any

from cyborg.cli.demo_view import format_record
from cyborg.scenarios.definitions import SCENARIOS


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "scenario",
        help="run a scenario (the thesis's A-D, or a listening one such as STOP) and check it",
        description="Run a scenario of the thesis (digest section 9) on simulated time. "
        + " ".join(f"{s.name}: {s.title}." for s in SCENARIOS.values()),
    )
    parser.add_argument(
        "name", metavar="NAME", help=f"which scenario: {', '.join(SCENARIOS)} (any case)"
    )
    parser.add_argument("--json", action="store_true", help="one JSON document on stdout")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument(
        "--ros", action="store_true", help="over ROS 1: every module its own process"
    )
    parser.set_defaults(func=run_scenario_command)


def run_scenario_command(args: argparse.Namespace) -> int:
    from cyborg.scenarios.runner import run_scenario, scenario

    spec = scenario(args.name)  # a CyborgError for an unknown name
    if not getattr(args, "verbose", 0):
        logging.getLogger("cyborg").setLevel(logging.ERROR)
    if args.ros:
        from cyborg.middleware.ros.scenarios import run_scenario_ros

        result = run_scenario_ros(spec.name, seed=args.seed)
    else:
        result = run_scenario(spec.name, seed=args.seed)
    return report(result, args.json, " over ROS" if args.ros else "")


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
