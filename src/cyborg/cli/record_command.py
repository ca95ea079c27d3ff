"""`cyborg record --log FILE [--ros [--master URI] | --ros2 [--domain-id N]]`: a live ROS
system's records to a file.

The recorder the embedded demo and the scenarios use (`cyborg.launch.recorder`),
run as its own node `cyborg_record` next to a system started with `cyborg ros up`
or `cyborg ros2 up` on this machine (found by its run file), or the one that
ROS_MASTER_URI, `--ros` or `--ros2` names (`cyborg.cli.attach_target`), writing the
same JSON lines as `--log` does, so `cyborg replay FILE` reads it. Ctrl+C stops it; every record is
on disk as it is written.
"""

from __future__ import annotations

import argparse
from typing import Any

from cyborg.cli.attach_target import START_ONE, attach, require_target
from cyborg.cli.middleware_options import add_middleware_options, chosen_middleware
from cyborg.launch.middlewares import PROCESS_MIDDLEWARES

RECORD_NODE = "cyborg_record"
"""Not `cyborg_recorder`: a scenario's own recorder node has that name."""


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "record",
        help="write a running ROS system's records (as --log does) for cyborg replay",
        description="Record a running ROS system into JSON lines that `cyborg replay` reads: "
        "the one `cyborg ros up` or `cyborg ros2 up` runs on this machine, else the ROS 1 "
        "system ROS_MASTER_URI names, or the one --ros or --ros2 names.",
    )
    parser.add_argument("--log", metavar="FILE", required=True, help="the JSON-lines file")
    parser.add_argument(
        "--force", action="store_true", help="replace a file that is not an earlier log"
    )
    add_middleware_options(
        parser, PROCESS_MIDDLEWARES, default="the system running on this machine"
    )
    parser.set_defaults(func=run_record)


def run_record(args: argparse.Namespace) -> int:
    from cyborg.cli.output_files import in_use, open_log
    from cyborg.home import home_dir

    target = require_target(
        chosen_middleware(args),
        args.domain_id,
        f"cyborg record attaches to a running ROS system, and none runs here: {START_ONE}; "
        "an embedded run records with `cyborg demo --log` or `cyborg scenario X --log`",
        args.master,
    )
    process = attach(target, RECORD_NODE)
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
