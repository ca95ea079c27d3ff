"""`cyborg record --log FILE [--ros2 [--domain-id N]]`: a live ROS system's records to a file.

The recorder the embedded demo and the scenarios use (`cyborg.launch.recorder`),
run as its own node `cyborg_record` next to a system started with `cyborg ros up`
(ROS_MASTER_URI set) or `cyborg ros2 up` (`--ros2`), writing the same JSON lines as
`--log` does, so `cyborg replay FILE` reads it. Ctrl+C stops it; every record is
on disk as it is written.
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from cyborg.errors import CyborgError

RECORD_NODE = "cyborg_record"
"""Not `cyborg_recorder`: a scenario's own recorder node has that name."""


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "record",
        help="write a running ROS system's records (as --log does) for cyborg replay",
        description="Record a running ROS 1 system (ROS_MASTER_URI set) or, with --ros2, a "
        "ROS 2 one, into JSON lines that `cyborg replay` reads.",
    )
    parser.add_argument("--log", metavar="FILE", required=True, help="the JSON-lines file")
    parser.add_argument(
        "--force", action="store_true", help="replace a file that is not an earlier log"
    )
    parser.add_argument("--ros2", action="store_true", help="record a ROS 2 system")
    parser.add_argument("--domain-id", type=int, help="ROS 2 domain (with --ros2)")
    parser.set_defaults(func=run_record)


def run_record(args: argparse.Namespace) -> int:
    from cyborg.cli.output_files import in_use, open_log
    from cyborg.home import home_dir

    if args.domain_id is not None and not args.ros2:
        raise CyborgError("--domain-id is for ROS 2: give --ros2 too")
    if not args.ros2 and not os.environ.get("ROS_MASTER_URI"):
        raise CyborgError(
            "cyborg record attaches to a running ROS system: set ROS_MASTER_URI (as `cyborg "
            "ros up` prints) or give --ros2; an embedded run records with `cyborg demo --log` "
            "or `cyborg scenario X --log`"
        )
    process = _process(args)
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


def _process(args: argparse.Namespace) -> Any:
    if args.ros2:
        from cyborg.cli.ros2_system_commands import in_ros2_env

        if args.domain_id is not None and not 0 <= args.domain_id <= 232:
            raise CyborgError(f"--domain-id must be 0-232, got {args.domain_id}")
        in_ros2_env()
        from cyborg.middleware.ros2.node import Ros2Process, Ros2Unavailable

        try:
            return Ros2Process(RECORD_NODE, domain_id=args.domain_id)
        except Ros2Unavailable as exc:
            raise CyborgError(f"--ros2: {exc}") from exc
    from cyborg.middleware.ros.node import RosProcess, RosUnavailable

    try:
        return RosProcess(RECORD_NODE)
    except RosUnavailable as exc:
        raise CyborgError(f"ROS_MASTER_URI is set, but: {exc}") from exc
