"""ROS 2 distributions side by side: the one the suite does not run on (Kilted, while the
suite runs on Jazzy) set up and running the system, and a module on one distribution
joining the system on the other, on the project's own types.

The suite's ROS 2 env is the selected distribution's (Jazzy unless `CYBORG_ROS2_DISTRO` or
the env named by `CYBORG_ROS2_ENV` says otherwise); the other one is made here by `cyborg
ros2 setup --distro` in its default cache folder (`$XDG_CACHE_HOME/cyborg/ros2-DISTRO`).
"""

from __future__ import annotations

import functools
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.middleware.ros2.env.distro import DISTROS, ENV_VAR, selected
from tests.ros2.netns import REPO, Namespace, cyborg_argv, namespace, require_ros2
from tests.scenario_report import why

HERE = Path(__file__).resolve().parent
OTHER = next(name for name in DISTROS if name != selected().name)
"""The distribution the rest of the suite does not run on."""


@functools.cache
def distro_python(name: str) -> str:
    """The interpreter of distribution `name`'s env, set up if needed (the suite's own env
    when it is of that distribution)."""
    require_ros2()
    if name == selected().name:
        return require_ros2()
    env = {k: v for k, v in os.environ.items() if k not in ("CYBORG_ROS2_ENV", ENV_VAR)}
    done = subprocess.run(
        [sys.executable, "-m", "cyborg.cli.main", "ros2", "setup", "--distro", name],
        capture_output=True,
        text=True,
        env=env,
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    python = next(
        line.removeprefix("python: ") for line in done.stdout.splitlines() if "python: " in line
    )
    return python.strip()


def on(ns: Namespace, name: str) -> dict[str, str]:
    """The namespace's environment with the system's processes on distribution `name`."""
    return dict(ns.env, CYBORG_ROS2_PYTHON=distro_python(name), **{ENV_VAR: name})


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


def _wait_for_nodes(ns: Namespace, env: dict[str, str], expected: set[str], log: str) -> str:
    deadline = time.monotonic() + 150
    nodes: set[str] = set()
    listed = ""
    while time.monotonic() < deadline and not expected <= nodes:
        run = ns.run(cyborg_argv("ros2", "list", "--wait", "3"), timeout=60, env=env)
        assert run.returncode == 0, run.stderr[-2000:]
        listed = run.stdout
        section = listed.split("topics:")[0]
        nodes = {line.strip() for line in section.splitlines()[1:] if line.strip()}
    missing = sorted(expected - nodes)
    assert not missing, f"missing {missing}; {log}:\n{ns.output(log)[-6000:]}"
    return listed


@pytest.mark.slow  # the other distribution's setup (a download the first time) and a scenario
@pytest.mark.timeout(1500)
def test_the_other_distribution_sets_up_runs_the_system_and_scenario_a(
    netns: Namespace,
) -> None:
    from cyborg.launch.catalog import MODULES

    env = on(netns, OTHER)
    probe = subprocess.run(
        [distro_python(OTHER), "-c", "import rclpy, importlib.metadata as m; "
         "print(m.version('ros-rclpy'))"],
        capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert probe.returncode == 0, probe.stderr
    expected_rclpy = {"jazzy": "7.", "kilted": "9."}[OTHER]
    assert probe.stdout.startswith(expected_rclpy), probe.stdout  # really the other one
    up = netns.start(cyborg_argv("ros2", "up"), "up.log", env=env)
    expected = {f"/{spec.node_name}" for spec in MODULES.values() if spec.default}
    listed = _wait_for_nodes(netns, env, expected, "up.log")
    assert "/cyborg_idle/idle [cyborg_controller/action/StateMachine]" in listed
    os.killpg(up.pid, signal.SIGTERM)
    up.wait(timeout=60)
    # 2.5x, as the other scenarios over processes (tests/ros2/test_system.py says why): at
    # the default 10x a behaviour's 2-s preemption limit is 0.2 s of wall time, near a
    # loaded 2-core machine's round trips (a loaded CI run failed this scenario at 10x);
    # speed is the bench's to measure
    run = netns.run(
        cyborg_argv("scenario", "A", "--ros2", "--distro", OTHER, "--speed", "2.5", "--json"),
        timeout=600,
        env=env,
    )
    result = json.loads(run.stdout)
    assert result["passed"], why(result, run.stderr, 3000)


@pytest.mark.slow  # two distributions' envs and a system
@pytest.mark.timeout(1500)
@pytest.mark.parametrize("system", sorted(DISTROS))
def test_a_plain_rclpy_module_on_one_distribution_joins_a_system_on_the_other(
    netns: Namespace, system: str
) -> None:
    """The greeter (plain rclpy) and the checks (the cyborg node API) on the other
    distribution, the controller, idle and the speaker gatekeeper on `system`: the
    greeter's event enters its state (a topic), the controller's goal reaches it (an
    action), its speech passes the gatekeeper (the sender is named across), the valid
    event `greeter_stop` cancels the goal; a service answers across."""
    module = next(name for name in DISTROS if name != system)
    system_env, module_env = on(netns, system), on(netns, module)
    greeter = REPO / "examples" / "plain_rclpy_module"
    netns.start(
        cyborg_argv("ros2", "up", "--modules", "idle,gatekeeper_speaker,controller",
                    "--add", str(greeter / "greeter.yaml")),
        "up.log", env=system_env,
    )  # fmt: skip
    netns.start(
        [distro_python(module), str(greeter / "greeter.py"), "--ros-args", "-p",
         "duration:=60.0"],
        "greeter.log", env=module_env,
    )  # fmt: skip
    run = netns.run([distro_python(module), str(HERE / "checks.py"), "greeter"], 200, module_env)
    assert run.returncode == 0, run.stderr[-3000:] + netns.output("up.log")[-2000:]
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["ENTERED"] == "greeter_greet idle"
    assert seen["SAID"] == "('Hello, nice to meet you.', '/cyborg_greeter')"
    assert seen["SPOKEN"] == "('Hello, nice to meet you.', '/cyborg_gatekeeper_speaker')"
    assert seen["LEFT"] == "greeter_stop idle"
    deadline = time.monotonic() + 20
    while "CANCELED" not in netns.output("greeter.log") and time.monotonic() < deadline:
        time.sleep(0.1)
    assert "CANCELED" in netns.output("greeter.log")

    # the adapter's own promises across: a service, and an action's goal, feedback,
    # preemption and cancel (`peers.py echo` on the system's side, the checks on the other)
    netns.start([distro_python(system), str(HERE / "peers.py"), "echo"], "peer.log", system_env)
    seen = {}
    for check in ("services", "actions"):
        done = netns.run([distro_python(module), str(HERE / "checks.py"), check], 150, module_env)
        assert done.returncode == 0, done.stderr[-3000:] + netns.output("peer.log")[-2000:]
        seen.update(line.partition(" ")[::2] for line in done.stdout.splitlines())
    assert seen["ANSWER"] == "echo:x 0.25 -0.5", seen
    status, message, feedback = seen["SUCCEEDED"].split(" ", 2)
    assert (status, message) == ("SUCCEEDED", "after") and int(feedback.rsplit("=", 1)[1]) >= 1
    assert (seen["FIRST"], seen["CANCELED"], seen["CANCEL_ALL"]) == ("PREEMPTED",) * 3, seen
