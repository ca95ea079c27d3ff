"""The node API on ROS 2 between processes, in a private network namespace.

A peer (`peers.py echo`, our adapter) runs beside a check (`checks.py`, our adapter too),
both with the ROS 2 env's interpreter; the test judges what the check observed.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import Namespace, namespace, python_argv


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


pytestmark = pytest.mark.timeout(180)


def _observed(ns: Namespace, check: str, *peer_flags: str) -> dict[str, str]:
    ns.start(python_argv("peers.py", "echo", *peer_flags), "peer.log")
    run = ns.run(python_argv("checks.py", check), timeout=150)
    assert run.returncode == 0, run.stderr[-3000:] + ns.output("peer.log")[-2000:]
    seen: dict[str, str] = {}
    for line in run.stdout.splitlines():
        key, _, value = line.partition(" ")
        seen[key] = value
    return seen


def test_a_subscriber_learns_which_node_published(netns: Namespace) -> None:
    seen = _observed(netns, "topics")
    assert seen["ECHO"] == "/cyborg_check|hi"  # the peer saw us as the sender
    assert seen["SENDER"] == "/cyborg_peer"  # and we see the peer
    assert seen["SENT_AGO"] == "True"  # and when it sent the message


def test_a_failing_callback_does_not_leave_the_node_deaf(netns: Namespace) -> None:
    seen = _observed(netns, "callback_fails")
    assert seen == {"FAILURES": "True", "HEARD": "True", "SPINNING": "True"}


def test_a_busy_node_of_a_composed_process_holds_up_none_of_the_others(
    netns: Namespace,
) -> None:
    run = netns.run(python_argv("checks.py", "composed_apart"), timeout=150)
    assert run.returncode == 0, run.stderr[-3000:]
    assert run.stdout.split() == ["BUSY", "True", "HEARD_WHILE_BUSY", "True"], run.stdout


def test_a_goal_to_a_free_server_executes_without_waiting_for_the_loop(
    netns: Namespace,
) -> None:
    run = netns.run(python_argv("checks.py", "executing_at_once"), timeout=150)
    assert run.returncode == 0, run.stderr[-3000:]
    assert run.stdout.split() == [
        "FIRST_EXECUTING_WITHOUT_LOOP", "True",  # as rclpy's own server reports it
        "FIRST_STARTED_WITHOUT_LOOP", "False",  # the module's execute runs on the loop
        "SECOND_EXECUTING_WITHOUT_LOOP", "False",  # the first must be preempted first
        "SECOND_EXECUTING_AFTER", "True",
    ], run.stdout  # fmt: skip


def test_services_answer_and_a_missing_one_is_unavailable(netns: Namespace) -> None:
    seen = _observed(netns, "services")
    assert seen["ANSWER"] == "echo:x 0.25 -0.5"
    assert seen["FAILED"] == "''"  # ROS 2 has no error reply: the empty response
    assert seen["MISSING"].startswith("unavailable")


def test_a_waiting_service_handler_holds_up_neither_calls_nor_topics(netns: Namespace) -> None:
    seen = _observed(netns, "busy")
    assert seen == {"ANSWERS": "slept slept", "CONCURRENT": "True", "ECHOES": "True"}


def test_actions_succeed_are_preempted_and_canceled(netns: Namespace) -> None:
    seen = _observed(netns, "actions")
    assert seen["SERVER"] == "True"
    status, message, feedback = seen["SUCCEEDED"].split(" ", 2)
    assert (status, message) == ("SUCCEEDED", "after")  # "after 1.5": split at the first space
    assert int(feedback.rsplit("=", 1)[1]) >= 1
    assert seen["FIRST_ACTIVE"] == "True"
    assert seen["SECOND_ACTIVE"] == "True"
    assert seen["FIRST"] == "PREEMPTED"  # a newer goal preempts the active one
    assert seen["CANCELED"] == "PREEMPTED"  # cancel of an active goal
    assert seen["CANCEL_ALL"] == "PREEMPTED"
    # finished goals leave the server's status list after RESULT_KEPT_SECONDS (rclpy's own
    # default would still list all five): only the goal executing now is in it
    assert seen["KEPT"] == "1"


def test_a_server_answering_before_rclpy_noted_the_request_loses_nothing(
    netns: Namespace,
) -> None:
    # Jazzy's rclpy dropped such an answer ("Ignoring unexpected goal response"): the goal
    # was never accepted, and a state's cancel timed out on a loaded machine
    seen = _observed(netns, "slow_requests")
    assert seen == {"QUICK": "SUCCEEDED", "ACTIVE": "True", "CANCELED": "PREEMPTED"}


def test_nodes_follow_the_simulated_clock(netns: Namespace) -> None:
    from tests.ros2.netns import cyborg_argv

    netns.start(cyborg_argv("ros2", "clock", "--start", "1000000000", "--speed", "5"), "clock.log")
    seen = _observed(netns, "sim_time", "--sim-time")
    assert 1_000_000_000 <= float(seen["OURS"]) < 1_000_000_600
    assert abs(float(seen["PEER"]) - float(seen["OURS"])) < 60
    assert 3.0 < float(seen["RATE"]) < 7.0  # five simulated seconds per wall second


def test_parameters_reach_late_joiners_and_are_the_setters_ros2_parameters(
    netns: Namespace,
) -> None:
    seen = _observed(netns, "parameters")
    assert seen["SEEN"] == "{'speech': ['cyborg_peer']}"
    assert seen["DECLARED"] == '{"speech": ["cyborg_peer"]}'
    assert seen["MINE"] == "[1, 2]"
