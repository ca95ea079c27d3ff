"""Two machines, simulated, on ROS 2: two network namespaces joined by a veth pair.

Host A (10.213.0.1) runs the controller and idle (`cyborg ros2 up`) and the user's side;
host B (10.213.0.2) runs the speaker gatekeeper (`cyborg ros2 node`), the plain rclpy
greeter and a node that never holds the speaker. Same ROS_DOMAIN_ID (the default, 0), Fast
DDS's default discovery: multicast over the veth, with no route or profile added.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from tests.netns_hosts import Hosts, two_hosts
from tests.ros2.netns import REPO, cyborg_argv, environment, python_argv, require_ros2


@pytest.fixture
def hosts(tmp_path: Path) -> Iterator[Hosts]:
    require_ros2()
    yield from two_hosts(tmp_path, environment(tmp_path))


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(300)
def test_a_module_on_another_machine_is_entered_preempted_and_gated(hosts: Hosts) -> None:
    from cyborg.names import TEXT_TO_SPEECH

    greeter = REPO / "examples" / "plain_rclpy_module"
    a, b = hosts.a, hosts.b
    a.start(cyborg_argv("ros2", "up", "--modules", "idle,controller",
                        "--add", str(greeter / "greeter.yaml")), "up.log")  # fmt: skip
    b.start(cyborg_argv("ros2", "node", "gatekeeper_speaker"), "gatekeeper.log")
    b.start([require_ros2(), str(greeter / "greeter.py"), "--ros-args", "-p", "duration:=60.0"],
            "greeter.log")  # fmt: skip
    b.start(python_argv("peers.py", "talker", "other_talker", TEXT_TO_SPEECH, "from other"),
            "other.log")  # fmt: skip
    run = a.run(python_argv("remote_checks.py"), timeout=250)
    logs = a.output("up.log")[-2000:] + b.output("gatekeeper.log")[-2000:]
    assert run.returncode == 0, run.stderr[-3000:] + logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["BEFORE"] == "[]"  # nobody holds the speaker: other_talker is dropped
    assert seen["ENTERED"] == "greeter_greet idle"  # the remote module's event entered it
    # its speech crossed to host B's gatekeeper and passed: the state gives it the speaker
    assert seen["SPOKEN"] == "('Hello, nice to meet you.', '/cyborg_gatekeeper_speaker')"
    assert seen["LEFT"] == "greeter_stop idle"  # preempted by a valid event from host A
    assert seen["ALL"] == "['Hello, nice to meet you.']"  # other_talker never passed
    assert "CANCELED" in _eventually(lambda: b.output("greeter.log"), "CANCELED")


def _eventually(read: Callable[[], str], text: str, timeout: float = 20.0) -> str:
    import time

    deadline = time.monotonic() + timeout
    while text not in (out := read()) and time.monotonic() < deadline:
        time.sleep(0.1)
    return out
