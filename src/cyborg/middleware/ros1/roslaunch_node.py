"""Entry of the overlay's `cyborg_node` script: what roslaunch runs for `<node>`.

`roslaunch` appends ROS arguments (`__name:=...`, `__log:=...`, remappings);
rospy reads them from `sys.argv` itself, the rest are ours:
`cyborg_node MODULE [--behaviour FILE] [--map FILE] [--seed N] [--profile NAME]`.
"""

from __future__ import annotations

import argparse
import logging
import sys

from cyborg.errors import CyborgError
from cyborg.launch.module_runner import make_config, run_module
from cyborg.middleware.ros1.system import process_opener


def main(argv: list[str] | None = None) -> int:
    args_in = [a for a in (sys.argv[1:] if argv is None else argv) if ":=" not in a]
    parser = argparse.ArgumentParser(prog="cyborg_node")
    parser.add_argument("module")
    parser.add_argument("--behaviour")
    parser.add_argument("--map")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--profile", default="default")
    args = parser.parse_args(args_in)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    try:
        config = make_config(args.behaviour, args.map, args.seed, profile=args.profile)
        return run_module(args.module, config, process_opener())
    except CyborgError as exc:
        print(f"cyborg_node: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
