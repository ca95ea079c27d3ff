"""The node API's promises (tests/conformance/promises.py) on ROS 1, against the suite's
rosmaster: with this process as the node, and a process of their own for the promises
that end the node they are given (rospy allows one node per process, and this one serves
the rest of the suite)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from tests.conformance.peer import ProcessPeer
from tests.conformance.promises import ENDS_THE_NODE, PROMISES, Host, expected
from tests.ros.conftest import HERE, ros_env

pytestmark = pytest.mark.ros


@pytest.mark.parametrize(
    "name", [expected("ros1", name) for name in PROMISES if name not in ENDS_THE_NODE]
)
def test_ros1_keeps_the_promise(ros: Any, master: str, ros_tmp: Path, name: str) -> None:
    env = ros_env(master, ros_tmp)
    PROMISES[name](Host(ros, None, lambda peer: ProcessPeer("ros1", peer, env)), ros.node)


@pytest.mark.parametrize("name", [expected("ros1", name) for name in sorted(ENDS_THE_NODE)])
def test_ros1_keeps_the_promise_on_a_node_of_its_own(master: str, ros_tmp: Path, name: str) -> None:
    run = subprocess.run(
        [sys.executable, str(HERE / "run_promises.py"), name],
        env=ros_env(master, ros_tmp),
        capture_output=True,
        text=True,
        timeout=100,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    found = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert found.get(name) == "kept", found.get(name, "not run: " + run.stderr[-1500:])
