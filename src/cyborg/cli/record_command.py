"""`cyborg record --log FILE [--ros2 [--domain-id N]]`: a live ROS system's records to a file.

The recorder the embedded demo and the scenarios use (`cyborg.launch.recorder`),
run as its own node `cyborg_record` next to a system started with `cyborg ros up`
or `cyborg ros2 up` on this machine (found by its run file), or the one that
ROS_MASTER_URI or `--ros2` names, writing the same JSON lines as
`--log` does, so `cyborg replay FILE` reads it. Ctrl+C stops it; every record is
on disk as it is written.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from cyborg.cli.attach_target import START_ONE, Target, require_target
from cyborg.cli.ros2_distro import add_distro_option
from cyborg.errors import CyborgError

RECORD_NODE = "cyborg_record"
"""Not `cyborg_recorder`: a scenario's own recorder node has that name."""


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "record",
        help="write a running ROS system's records (as --log does) for cyborg replay",
        description="Record a running ROS system into JSON lines that `cyborg replay` reads: "
        "the one `cyborg ros up` or `cyborg ros2 up` runs on this machine, else the ROS 1 "
        "system ROS_MASTER_URI names, or with --ros2 a ROS 2 one.",
    )
    parser.add_argument("--log", metavar="FILE", required=True, help="the JSON-lines file")
    parser.add_argument(
        "--force", action="store_true", help="replace a file that is not an earlier log"
    )
    parser.add_argument("--ros2", action="store_true", help="record a ROS 2 system")
    add_distro_option(parser)
    parser.add_argument("--domain-id", type=int, help="ROS 2 domain (with --ros2)")
    parser.set_defaults(func=run_record)


def run_record(args: argparse.Namespace) -> int:
    from cyborg.cli.output_files import in_use, open_log
    from cyborg.home import home_dir

    target = require_target(
        args.ros2,
        args.domain_id,
        f"cyborg record attaches to a running ROS system, and none runs here: {START_ONE}; "
        "an embedded run records with `cyborg demo --log` or `cyborg scenario X --log`",
    )
    process = _process(target)
    log = None
    try:
        log = open_log(args.log, force=args.force, protected=in_use(home_dir(create=False)))
        from cyborg.launch.recorder import Recorder

        recorder = Recorder(process.node)
        recorder.start_clock()
        recorder.listen(log.write)
        print(f"recording as {process.node.name} to {args.log} (Ctrl+C stops)", flush=True)
        process.run_forever()
    except KeyboardInterrupt:
        pass
    finally:
        process.shutdown()
        if log is not None:
            log.close()
    return 0


def _process(target: Target) -> Any:
    if target.middleware == "ros2":
        from cyborg.cli.ros2_system_commands import in_ros2_env

        if target.domain_id is not None and not 0 <= target.domain_id <= 232:
            raise CyborgError(f"--domain-id must be 0-232, got {target.domain_id}")
        in_ros2_env()
        _say(target)
        from cyborg.middleware.ros2.node import Ros2Process, Ros2Unavailable

        try:
            return Ros2Process(RECORD_NODE, domain_id=target.domain_id)
        except Ros2Unavailable as exc:
            raise CyborgError(f"--ros2: {exc}") from exc
    _say(target)
    from cyborg.middleware.ros.node import RosProcess, RosUnavailable

    try:
        return RosProcess(RECORD_NODE)
    except RosUnavailable as exc:
        raise CyborgError(f"ROS_MASTER_URI is set, but: {exc}") from exc


def _say(target: Target) -> None:
    """How the system was found, once (a ROS 2 command says it after its re-run)."""
    if target.found:
        print(f"cyborg: {target.found}", file=sys.stderr, flush=True)
