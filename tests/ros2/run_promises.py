"""Runs the node API's promises in one ROS 2 process and prints `NAME verdict` for each
(`run_promises.py [NAME ...]`); tests/ros2/test_conformance.py judges the lines."""

from __future__ import annotations

import sys


def main(only: list[str]) -> None:
    from cyborg.middleware.ros2.node import Ros2Process
    from tests.conformance.peer import ProcessPeer
    from tests.conformance.promises import Host, run_all

    process = Ros2Process("cyborg_conformance", sim_time=False)
    host = Host(process, process.add_node, lambda peer: ProcessPeer("ros2", peer))
    try:
        for name, verdict in run_all(host, process.node, only or None).items():
            print(name, verdict.replace("\n", " "), flush=True)
    finally:
        process.shutdown()


if __name__ == "__main__":
    main(sys.argv[1:])
