"""The system on ROS 2: every module its own process, in a private network namespace."""

from __future__ import annotations

import json
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.greeter_walk import FREE_TO_TALK
from tests.ros2.netns import Namespace, cyborg_argv, namespace, python_argv
from tests.scenario_report import why


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


@pytest.mark.timeout(180)
def test_the_gatekeeper_drops_speech_from_a_node_without_the_resource(netns: Namespace) -> None:
    from cyborg.names import TEXT_TO_SPEECH

    netns.start(cyborg_argv("ros2", "node", "gatekeeper_speaker"), "gatekeeper.log")
    netns.start(python_argv("peers.py", "talker", "allowed_talker", TEXT_TO_SPEECH, "from allowed"),
                "allowed.log")  # fmt: skip
    netns.start(python_argv("peers.py", "talker", "other_talker", TEXT_TO_SPEECH, "from other"),
                "other.log")  # fmt: skip
    run = netns.run(python_argv("checks.py", "gatekeeper"), timeout=150)
    assert run.returncode == 0, run.stderr[-3000:] + netns.output("gatekeeper.log")[-2000:]
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["INPUT_PUBLISHERS"] == "2"  # both talkers reached the gatekeeper's input
    assert seen["HEARD"] == "['from allowed']"  # the other one was dropped
    assert int(seen["COUNT"]) >= 3


@pytest.mark.timeout(240)
def test_the_plain_rclpy_module_is_entered_preempted_and_sees_the_cancel(
    netns: Namespace,
) -> None:
    from tests.ros2.netns import REPO, require_ros2

    greeter = REPO / "examples" / "plain_rclpy_module"
    netns.start(
        cyborg_argv("ros2", "up", "--modules", "idle,gatekeeper_speaker,controller",
                    "--add", str(greeter / "greeter.yaml")),
        "up.log",
    )  # fmt: skip
    netns.start(
        [require_ros2(), str(greeter / "greeter.py"), "--ros-args", "-p", "duration:=60.0"],
        "greeter.log",
    )
    run = netns.run(python_argv("checks.py", "greeter"), timeout=200)
    assert run.returncode == 0, run.stderr[-3000:] + netns.output("up.log")[-2000:]
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["ENTERED"] == "greeter_greet idle"  # it joined: its event entered its state
    assert seen["SAID"] == "('Hello, nice to meet you.', '/cyborg_greeter')"
    # the speaker gatekeeper let it through: the state gives the greeter the speaker
    assert seen["SPOKEN"] == "('Hello, nice to meet you.', '/cyborg_gatekeeper_speaker')"
    assert seen["LEFT"] == "greeter_stop idle"  # preempted by a valid event
    deadline = time.monotonic() + 20
    while "CANCELED" not in netns.output("greeter.log") and time.monotonic() < deadline:
        time.sleep(0.1)
    assert "CANCELED" in netns.output("greeter.log")  # and it saw the cancel


@pytest.mark.slow  # the long forms of the test above: the whole system, a minute or more
@pytest.mark.timeout(480)
@pytest.mark.parametrize("module", ["greeter", "waver"])
def test_an_example_module_takes_the_whole_robot_as_documented(
    netns: Namespace, module: str
) -> None:
    """examples/plain_rclpy_module/README.md (`cyborg ros2 up --add greeter.yaml` and the
    greeter) and docs/writing-a-module.md (the waver as a plugin), with every module,
    motivator included; the default behaviour unedited. The module's state takes the robot
    from idle, from the conversation it leads to, and from wandering, and the module
    speaks through the speaker gatekeeper each time."""
    from tests.ros2.netns import REPO, require_ros2

    examples = REPO / "examples"
    if module == "greeter":
        netns.start(
            cyborg_argv("ros2", "up", "--add", str(examples / "plain_rclpy_module/greeter.yaml")),
            "up.log",
        )
        netns.start(
            [require_ros2(), str(examples / "plain_rclpy_module/greeter.py"),
             "--ros-args", "-p", "duration:=2.0"],
            "module.log",
        )  # fmt: skip
    else:
        netns.start(
            cyborg_argv("ros2", "up", "--add", str(examples / "node_api_module/waver.yaml"),
                        "--plugin",
                        f"cyborg_waver={examples / 'node_api_module/waver.py'}:start"),
            "up.log",
        )  # fmt: skip
    run = netns.run(python_argv("checks.py", f"whole_{module}"), timeout=420)
    logs = run.stderr[-3000:] + netns.output("up.log")[-2000:]
    logs += netns.output("module.log")[-1500:] if module == "greeter" else ""
    assert run.returncode == 0, logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    event = "greeter_greet" if module == "greeter" else "waver_wave"
    name, _, first = seen.get("FROM_README", "").partition(" ")
    assert (name, first in FREE_TO_TALK) == (event, True), (run.stdout, logs)
    for key, source in [
        ("FROM_README", first),
        ("FROM_IDLE", "idle"),
        ("FROM_CONVERSATION", "conversation"),
        ("FROM_WANDERING", "navigation_moving"),
    ]:
        assert seen.get(key) == f"{event} {source}", (run.stdout, logs)
        assert seen.get(f"{key}_SPOKEN") == "True", (run.stdout, logs)  # through the gatekeeper
        assert seen.get(f"{key}_LEFT") == "succeeded conversation", (run.stdout, logs)


def _scenario(ns: Namespace, name: str, speed: float) -> dict[str, Any]:
    run = ns.run(
        cyborg_argv("scenario", name, "--ros2", "--json", "--speed", str(speed)), timeout=560
    )
    assert run.stdout.strip(), run.stderr[-3000:]
    result: dict[str, Any] = json.loads(run.stdout)
    assert result["passed"], why(result, run.stderr, 3000)
    assert run.returncode == 0
    return result


def _no_cyborg_process_left(ns: Namespace) -> None:
    """Nothing of the run is left in the namespace (only its holder)."""
    deadline = time.monotonic() + 10
    while ns.members() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not ns.members()


# every scenario of the thesis, at the speeds ROS 1 runs them (A's command races the
# motivator's music in simulated time at 5x, docs/ros.md)
@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(600)
# Speeds: a behaviour's limits are simulated seconds (a module gets 2 s to confirm a
# preemption), so at N times real time they shrink to 1/N in wall time, while the
# middleware's round trips stay wall time. At 5x and 10x a loaded 2-core CI machine's
# round trips came near those limits (scenario C's preemption, D's question order), so
# C and D run at 2.5x here, as A does, where every limit stays well above them: these
# tests check behaviour, and speed is `cyborg bench`'s to measure.
@pytest.mark.parametrize(("name", "speed"), [("A", 2.5), ("B", 5.0), ("C", 2.5), ("D", 2.5)])
def test_the_scenarios_pass_over_ros2_with_every_module_its_own_process(
    netns: Namespace, name: str, speed: float
) -> None:
    result = _scenario(netns, name, speed)
    if name == "D":
        senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
        assert {"cyborg_motivator", "cyborg_conversation"} <= senders  # other processes
    _no_cyborg_process_left(netns)


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(600)
@pytest.mark.parametrize("name", ["CHANGE_OF_MIND", "NEVER_MIND", "ON_THE_WAY"])
def test_listening_on_the_way_over_ros2(netns: Namespace, name: str) -> None:
    result = _scenario(netns, name, 2.0)
    senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
    assert "cyborg_navigation" in senders  # the trip's events came from another process


# issue 28's conversation scenarios (cyborg.scenarios.conversation_scenarios)
@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(600)
@pytest.mark.parametrize("name", ["ABOUT_ITSELF", "OFFER_REQUEST", "COOL_DOWN", "STAY"])
def test_issue_28s_conversation_scenarios_over_ros2(netns: Namespace, name: str) -> None:
    result = _scenario(netns, name, 2.0)
    senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
    assert {"cyborg_conversation", "cyborg_navigation"} & senders  # other processes
    _no_cyborg_process_left(netns)


@pytest.mark.timeout(300)
def test_ros2_up_starts_separate_nodes_lists_them_and_stops_them_all(netns: Namespace) -> None:
    from cyborg.launch.catalog import MODULES

    up = netns.start(cyborg_argv("ros2", "up"), "up.log")
    expected = {f"/{spec.node_name}" for spec in MODULES.values() if spec.default}
    deadline = time.monotonic() + 120
    nodes: set[str] = set()
    while time.monotonic() < deadline and not expected <= nodes:
        listed = netns.run(cyborg_argv("ros2", "list", "--wait", "3"), timeout=60)
        assert listed.returncode == 0, listed.stderr[-2000:]
        section = listed.stdout.split("topics:")[0]
        nodes = {line.strip() for line in section.splitlines()[1:] if line.strip()}
    assert expected <= nodes, (
        f"missing {sorted(expected - nodes)}; up.log:\n{netns.output('up.log')[-6000:]}"
    )
    assert "/cyborg_controller/state_change [cyborg_controller/msg/SystemState]" in listed.stdout
    actions = listed.stdout.split("actions:")[1]
    assert "/cyborg_idle/idle [cyborg_controller/action/StateMachine]" in actions
    assert "/rosarnl_node/move_base [nav2_msgs/action/NavigateToPose]" in actions  # Nav2's
    echo = netns.run(
        cyborg_argv("ros2", "echo", "/cyborg_controller/state_change", "--count", "1",
                    "--timeout", "90"),
        timeout=120,
    )  # fmt: skip
    assert echo.returncode == 0, echo.stderr[-2000:]
    assert "to_system_state" in echo.stdout
    import os

    os.killpg(up.pid, signal.SIGTERM)
    up.wait(timeout=60)
    _no_cyborg_process_left(netns)
