"""The navigation module drives Nav2 (`--base nav2`) over ROS 2: against a stand-in that
speaks Nav2's interface exactly (tests/ros2/nav2_standin.py, plain rclpy), in a private
network namespace. A trip succeeds with Nav2's feedback told on the way and the map from
`/map` refusing a place inside an obstacle; Nav2's abort ends the state with Nav2's reason
and the robot says it is stuck; without Nav2 the state aborts at once, naming it."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import Namespace, cyborg_argv, namespace, python_argv

NAVIGATION = cyborg_argv("-v", "ros2", "node", "navigation", "--base", "nav2")
"""INFO: the module logs when it plans on the map it got from /map."""


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


def _wait_for(ns: Namespace, log: str, text: str, timeout: float) -> None:
    """Until `text` is in the process's log (it is ready), or the log so far as failure."""
    deadline = time.monotonic() + timeout
    while text not in ns.output(log):
        assert time.monotonic() < deadline, f"no {text!r} in {log}:\n{ns.output(log)[-3000:]}"
        time.sleep(0.1)


def _run(ns: Namespace, mode: str) -> dict[str, str]:
    if mode != "absent":
        ns.start(python_argv("nav2_standin.py"), "nav2.log")
    ns.start(NAVIGATION, "navigation.log")
    if mode != "absent":
        # the module plans on Nav2's map once it has it (transient local: it comes at once)
        _wait_for(ns, "navigation.log", "planning on the map from /map", timeout=90)
    run = ns.run(python_argv("nav2_checks.py", mode), timeout=200)
    logs = ns.output("navigation.log")[-3000:] + ns.output("nav2.log")[-1500:]
    assert run.returncode == 0, run.stderr[-3000:] + logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    seen["_logs"] = logs
    return seen


@pytest.mark.timeout(300)
def test_a_trip_with_nav2_uses_its_map_its_feedback_and_its_goal(netns: Namespace) -> None:
    seen = _run(netns, "trip")
    logs = seen["_logs"]
    # Nav2's map: the elevator is in an occupied block, so it is refused before any trip
    assert seen["REFUSED"].startswith("ABORTED no route to elevator: "), logs
    refused = "I know where the elevator is, but I cannot get there from here."
    assert seen["UNREACHABLE"] == refused, logs
    assert seen["COMMAND"] == "True" and seen["PLANNED"] == "True", logs
    # Nav2 got the goal on its own action, in the map frame, at the cafeteria
    assert seen["NAV2_GOAL"] == "-11 15 map", logs
    # "how long" told from Nav2's feedback: 125 s and 42 m left (not the route's 19 m)
    assert seen["HOW_LONG"] == (
        "We will be there in about 2 minutes, about 40 metres left to the cafeteria."
    ), logs
    assert seen["MOVING"] == "SUCCEEDED arrived at cafeteria", logs


@pytest.mark.timeout(300)
def test_nav2_aborting_aborts_the_trip_with_its_reason_and_the_robot_says_so(
    netns: Namespace,
) -> None:
    seen = _run(netns, "abort")
    logs = seen["_logs"]
    assert seen["MOVING"] == (
        "ABORTED could not reach cafeteria: Nav2 error 105: Failed to create a plan"
    ), logs
    assert "moving: could not reach cafeteria: Nav2 error 105" in logs
    assert seen["TALKING"] == "I am stuck, I cannot get to the cafeteria.", logs


@pytest.mark.timeout(300)
def test_without_nav2_the_trip_aborts_at_once_naming_what_is_missing(netns: Namespace) -> None:
    seen = _run(netns, "absent")
    logs = seen["_logs"]
    assert seen["MOVING"] == ("ABORTED Nav2 is not running: no action server /navigate_to_pose"), (
        logs
    )
    assert "moving: Nav2 is not running: no action server /navigate_to_pose" in logs
    assert seen["TALKING"] == "I am stuck, I cannot get to the cafeteria.", logs
