"""Two machines, simulated, on ROS 1: two network namespaces joined by a veth pair.

Host A (10.213.0.1) runs the master, the controller and idle; host B (10.213.0.2) the
speaker gatekeeper (`cyborg ros node`), the plain rospy greeter and a node that never holds
the speaker. Every process has ROS_MASTER_URI=http://10.213.0.1:PORT and ROS_IP set to its
own host's address (ROS_HOSTNAME unset: it would win over ROS_IP).
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.netns_hosts import ADDRESS_A, Host, Hosts, two_hosts
from tests.ros.conftest import REPO, free_port, ros_env

pytestmark = pytest.mark.ros
GREETER = REPO / "examples" / "plain_rospy_module"
HERE = Path(__file__).resolve().parent


@pytest.fixture
def hosts(tmp_path: Path) -> Iterator[Hosts]:
    yield from two_hosts(tmp_path, dict(ros_env("http://unset", tmp_path)))


def _env(host: Host, master: str) -> dict[str, str]:
    env = dict(host.env, ROS_MASTER_URI=master, ROS_IP=host.address)
    env.pop("ROS_HOSTNAME", None)
    return env


def cyborg(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(300)
def test_a_module_on_another_machine_is_entered_preempted_and_gated(hosts: Hosts) -> None:
    a, b = hosts.a, hosts.b
    master = f"http://{ADDRESS_A}:{free_port()}"
    on_a, on_b = _env(a, master), _env(b, master)
    a.start(["rosmaster", "--core", "-p", master.rsplit(":", 1)[1]], "master.log", on_a)
    a.start(cyborg("ros", "node", "idle"), "idle.log", on_a)
    fragments = [
        "--add",
        str(GREETER / "greeter.yaml"),
        "--add",
        str(HERE / "two_machines_stop.yaml"),
    ]
    a.start(cyborg("ros", "node", "controller", *fragments), "controller.log", on_a)
    b.start(cyborg("ros", "node", "gatekeeper_speaker"), "gatekeeper.log", on_b)
    b.start([sys.executable, str(GREETER / "greeter.py"), "_duration:=60"], "greeter.log", on_b)
    b.start([sys.executable, str(HERE / "remote_checks.py"), "talker"], "other.log", on_b)
    run = a.run([sys.executable, str(HERE / "remote_checks.py"), "user"], 250, on_a)
    logs = "".join(a.output(f)[-1500:] for f in ("master.log", "controller.log"))
    logs += "".join(b.output(f)[-1500:] for f in ("gatekeeper.log", "greeter.log"))
    assert run.returncode == 0, run.stderr[-3000:] + logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["BEFORE"] == "[]", logs  # nobody holds the speaker: other_talker is dropped
    assert seen["ENTERED"] == "greeter_greet idle"  # the remote module's event entered it
    assert seen["SPOKEN"] == "True"  # its speech passed host B's gatekeeper while it held it
    assert seen["LEFT"] == "greeter_stop idle"  # preempted by a valid event from host A
    assert seen["ALL"] == "['Hello, nice to meet you.']"  # other_talker never passed
