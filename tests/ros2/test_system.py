"""The system on ROS 2: every module its own process, in a private network namespace."""

from __future__ import annotations

import json
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.ros2.netns import Namespace, cyborg_argv, namespace, python_argv


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


@pytest.mark.timeout(180)
def test_the_gatekeeper_drops_speech_from_a_node_without_the_resource(netns: Namespace) -> None:
    from cyborg.modules.speech import SAY_TOPIC

    netns.start(cyborg_argv("ros2", "node", "gatekeeper_speaker"), "gatekeeper.log")
    netns.start(python_argv("peers.py", "talker", "allowed_talker", SAY_TOPIC, "from allowed"),
                "allowed.log")  # fmt: skip
    netns.start(python_argv("peers.py", "talker", "other_talker", SAY_TOPIC, "from other"),
                "other.log")  # fmt: skip
    run = netns.run(python_argv("checks.py", "gatekeeper"), timeout=150)
    assert run.returncode == 0, run.stderr[-3000:] + netns.output("gatekeeper.log")[-2000:]
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["INPUT_PUBLISHERS"] == "2"  # both talkers reached the gatekeeper's input
    assert seen["HEARD"] == "['from allowed']"  # the other one was dropped
    assert int(seen["COUNT"]) >= 3


def _scenario(ns: Namespace, name: str, speed: float) -> dict[str, Any]:
    run = ns.run(
        cyborg_argv("scenario", name, "--ros2", "--json", "--speed", str(speed)), timeout=560
    )
    assert run.stdout.strip(), run.stderr[-3000:]
    result: dict[str, Any] = json.loads(run.stdout)
    assert result["passed"], (result["found"], result["checks"], run.stderr[-3000:])
    assert run.returncode == 0
    return result


def _no_cyborg_process_left(ns: Namespace) -> None:
    """Nothing of the run is left in the namespace (only its holder)."""
    listed = ns.run(["sh", "-c", "ps -e -o pid=,args= | grep 'cyborg' | grep -v grep || true"],
                    timeout=30)  # fmt: skip
    own = {str(p.pid) for p in ns.procs} | {str(ns.holder.pid)}
    left = [
        line for line in listed.stdout.splitlines()
        if line.split()[0] not in own and "ps -e" not in line and "checks.py" not in line
        and ("cli.main" in line or "peers.py" in line)
    ]  # fmt: skip
    assert not left, left


@pytest.mark.timeout(600)
@pytest.mark.parametrize(("name", "speed"), [("D", 10.0), ("B", 10.0), ("C", 10.0), ("A", 5.0)])
def test_the_scenarios_pass_over_ros2_with_every_module_its_own_process(
    netns: Namespace, name: str, speed: float
) -> None:
    result = _scenario(netns, name, speed)
    if name == "D":
        senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
        assert {"cyborg_motivator", "cyborg_conversation"} <= senders  # other processes
    _no_cyborg_process_left(netns)


@pytest.mark.timeout(180)
def test_ros2_up_starts_separate_nodes_lists_them_and_stops_them_all(netns: Namespace) -> None:
    from cyborg.launch.catalog import MODULES

    up = netns.start(cyborg_argv("ros2", "up"), "up.log")
    expected = {f"/{spec.node_name}" for spec in MODULES.values()}
    deadline = time.monotonic() + 120
    nodes: set[str] = set()
    while time.monotonic() < deadline and not expected <= nodes:
        listed = netns.run(cyborg_argv("ros2", "list", "--wait", "1"), timeout=60)
        assert listed.returncode == 0, listed.stderr[-2000:]
        section = listed.stdout.split("topics:")[0]
        nodes = {line.strip() for line in section.splitlines()[1:] if line.strip()}
    assert expected <= nodes, (expected - nodes, netns.output("up.log")[-3000:])
    assert "/cyborg_controller/state_change [cyborg_controller/msg/SystemState]" in listed.stdout
    assert (
        "/cyborg_idle/idle [cyborg_controller/action/StateMachine]"
        in listed.stdout.split("actions:")[1]
    )
    echo = netns.run(
        cyborg_argv("ros2", "echo", "/cyborg_controller/state_change", "--count", "1",
                    "--timeout", "30"),
        timeout=60,
    )  # fmt: skip
    assert echo.returncode == 0, echo.stderr[-2000:]
    assert "to_system_state" in echo.stdout
    import os

    os.killpg(up.pid, signal.SIGTERM)
    up.wait(timeout=60)
    _no_cyborg_process_left(netns)
