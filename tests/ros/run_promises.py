"""Runs node API promises in a ROS 1 process of their own and prints `NAME verdict` for
each (`run_promises.py NAME ...`): those that end the node they are given (ENDS_THE_NODE),
which the suite's one node (tests/ros/conftest.py) must not be, as rospy allows one node
per process. tests/ros/test_conformance.py starts it and judges the lines."""

from __future__ import annotations

import sys


def main(only: list[str]) -> None:
    from cyborg.middleware.ros1.node import RosProcess
    from tests.conformance.promises import Host, run_all

    process = RosProcess("cyborg_conformance", sim_time=False)
    try:
        for name, verdict in run_all(Host(process), process.node, only).items():
            print(name, verdict.replace("\n", " "), flush=True)
    finally:
        process.shutdown()


if __name__ == "__main__":
    main(sys.argv[1:])
