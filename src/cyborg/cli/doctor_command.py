"""`cyborg doctor`: one line per optional part, whether it is there, how to install it."""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "doctor",
        help="which optional parts are installed (ROS 1, ROS 2, graphviz, espeak-ng, ...)",
        description="Check the optional parts (ROS 1, ROS 2, graphviz, espeak-ng, an audio "
        "device, Chromium): one line each, with the command that installs a missing one. "
        "Changes nothing; exits 0.",
    )
    parser.add_argument("--json", action="store_true", help="the checks as JSON")
    parser.set_defaults(func=run_doctor)


def run_doctor(args: argparse.Namespace) -> int:
    from cyborg.doctor import run_all

    checks = run_all()
    if args.json:
        print(json.dumps([asdict(c) for c in checks], indent=2))
    else:
        for check in checks:
            print(check.line())
    return 0
