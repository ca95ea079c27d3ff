"""`cyborg ros2 up --compose`: the modules as nodes in few processes, the graph unchanged
(issue 35), in a private network namespace."""

from __future__ import annotations

import json
import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.ros2.netns import Namespace, cyborg_argv, namespace, python_argv
from tests.scenario_report import why


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


def _module_processes(ns: Namespace) -> list[str]:
    """Command lines of the module processes (`ros2 node ...`) in the namespace."""
    return [m for m in ns.members() if " ros2 node " in m]


def _pid_of(ns: Namespace, words: str) -> int:
    """The pid of the namespace's process whose command line contains `words`."""
    ours = os.readlink(ns.netns)
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if os.readlink(entry / "ns" / "net") != ours:
                continue
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if words in cmdline and not cmdline.startswith("nsenter"):
            return int(entry.name)
    raise AssertionError(f"no process {words!r} in {ns.members()}")


def _wait_ready(ns: Namespace, log: str, timeout: float = 120) -> str:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for line in ns.output(log).splitlines():
            if line.startswith(("cyborg: ready in", "cyborg: not ready")):
                return line
        time.sleep(0.1)
    raise AssertionError(f"no ready line: {ns.output(log)[-3000:]}")


@pytest.mark.timeout(240)
def test_the_plain_rclpy_module_works_against_a_composed_system(netns: Namespace) -> None:
    """The plain-rclpy greeter, its own process, beside controller, idle and the speaker
    gatekeeper as three nodes of one process: entered, heard through the gatekeeper (which
    names the greeter as the words' sender), preempted; and `up` says when it is ready."""
    from tests.ros2.netns import REPO, require_ros2

    greeter = REPO / "examples" / "plain_rclpy_module"
    netns.start(
        cyborg_argv("ros2", "up", "--compose", "--modules", "idle,gatekeeper_speaker,controller",
                    "--add", str(greeter / "greeter.yaml")),
        "up.log",
    )  # fmt: skip
    ready = _wait_ready(netns, "up.log")
    assert ready.startswith("cyborg: ready in"), ready
    assert "3 nodes in 1 process on ROS 2 domain 0" in netns.output("up.log")
    (composed,) = _module_processes(netns)  # one module process, holding the three nodes
    assert "ros2 node gatekeeper_speaker,idle,controller" in composed
    netns.start(
        [require_ros2(), str(greeter / "greeter.py"), "--ros-args", "-p", "duration:=60.0"],
        "greeter.log",
    )
    run = netns.run(python_argv("checks.py", "greeter"), timeout=200)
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


def _heavy(ns: Namespace, modules: str) -> list[str]:
    run = ns.run(python_argv("compose_checks.py", "imports", modules), timeout=120)
    assert run.returncode == 0, run.stderr[-3000:]
    heavy: list[str] = json.loads(run.stdout.strip().splitlines()[-1])["heavy"]
    return heavy


@pytest.mark.timeout(240)
def test_a_composed_process_imports_only_what_its_modules_use(netns: Namespace) -> None:
    """No planner (scipy, scikit-image), plots or web stack in a process of modules that
    do not plan; the planner, and still no plots or web stack, in one that holds them all."""
    light = "emotion,text_to_speech,gatekeeper_speaker,idle,music,conversation,joke,controller"
    assert _heavy(netns, light) == []
    from cyborg.launch.embedded import ordered_modules

    everything = ",".join(spec.name for spec in ordered_modules())
    assert _heavy(netns, everything) == ["scipy", "skimage"]


def _on_first_call() -> set[str]:
    """The base's services navigation calls only when it first wanders or stops: a service
    client is made at its first call, and whether that falls before the snapshot is the
    robot's doing, not the form's."""
    from cyborg.names import BASE_STOP, BASE_WANDER

    return {f"{BASE_WANDER} ['std_srvs/srv/Empty']", f"{BASE_STOP} ['std_srvs/srv/Empty']"}


def _graph(ns: Namespace, args: list[str]) -> dict[str, Any]:
    from cyborg.launch.catalog import MODULES

    up = ns.start(cyborg_argv("ros2", "up", *args), "up.log")
    _wait_ready(ns, "up.log")
    nodes = ",".join(spec.node_name for spec in MODULES.values() if spec.default)
    run = ns.run(python_argv("compose_checks.py", "graph", nodes), timeout=240)
    assert run.returncode == 0, run.stderr[-3000:]
    os.killpg(up.pid, signal.SIGTERM)
    up.wait(timeout=60)
    deadline = time.monotonic() + 15
    while ns.members() and time.monotonic() < deadline:
        time.sleep(0.1)
    graph: dict[str, Any] = json.loads(run.stdout.strip().splitlines()[-1])
    return graph


@pytest.mark.slow  # two whole systems one after the other: CI's long step
@pytest.mark.timeout(600)
def test_composed_or_not_the_graph_is_the_same(netns: Namespace) -> None:
    """Node names, each node's topics with their types and QoS, services, clients and
    parameters: the same with one process per module and with every module in one."""
    separate = _graph(netns, [])
    composed = _graph(netns, ["--compose"])
    assert separate.keys() == composed.keys()
    lazy = _on_first_call()
    for graph in (separate, composed):
        for seen in graph.values():
            seen["clients"] = [c for c in seen["clients"] if c not in lazy]
    for node, seen in separate.items():
        assert composed[node] == seen, node
    assert any(k.startswith("pub ") for k in separate["/cyborg_controller"]["topics"])


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(600)
# Speeds: a behaviour's limits are simulated seconds (a module gets 2 s to confirm a
# preemption), so at N times real time they shrink to 1/N in wall time, while the
# middleware's round trips stay wall time. At 5x and 10x a loaded 2-core CI machine's
# round trips came near those limits (scenario C's preemption, D's question order), so
# C and D run at 2.5x here, as A does, where every limit stays well above them: these
# tests check behaviour, and speed is `cyborg bench`'s to measure.
@pytest.mark.parametrize(("name", "speed"), [("A", 2.5), ("B", 5.0), ("C", 2.5), ("D", 2.5)])
def test_the_scenarios_pass_over_ros2_composed(netns: Namespace, name: str, speed: float) -> None:
    run = netns.run(
        cyborg_argv("scenario", name, "--ros2", "--compose", "--json", "--speed", str(speed)),
        timeout=560,
    )
    assert run.stdout.strip(), run.stderr[-3000:]
    result: dict[str, Any] = json.loads(run.stdout)
    assert result["passed"], why(result, run.stderr, 3000)
    assert run.returncode == 0


@pytest.mark.slow  # a system, a crash and the controller's timeouts: half a minute or more
@pytest.mark.timeout(300)
def test_a_crashed_composed_process_takes_only_its_modules(netns: Namespace) -> None:
    """Music alone, idle and the controller composed beside it: kill the music process while
    it plays. The launcher reports the process; the controller leaves music by itself, and
    a later music_play enters music and aborts back to idle for want of its server; the
    composed idle and controller keep running."""
    netns.start(
        cyborg_argv("ros2", "up", "--modules", "idle,music,controller", "--compose", "music"),
        "up.log",
    )
    _wait_ready(netns, "up.log")
    assert "3 nodes in 2 processes" in netns.output("up.log")
    music = _pid_of(netns, "ros2 node music ")
    run = netns.run(python_argv("compose_checks.py", "crash", str(music)), timeout=240)
    logs = run.stderr[-3000:] + netns.output("up.log")[-3000:]
    assert run.returncode == 0, logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["MUSIC_BEFORE"] == "True", (run.stdout, logs)
    assert seen["LEFT_MUSIC"] == "idle", (run.stdout, logs)
    assert seen["LEFT_BY"] == "aborted", (run.stdout, logs)
    assert seen["MUSIC_AGAIN_ENTERED"] == "True", (run.stdout, logs)
    assert seen["MUSIC_AGAIN_LEFT_BY"] == "aborted", (run.stdout, logs)
    assert "not reachable" in seen["MUSIC_AGAIN_REASON"], (run.stdout, logs)
    assert seen["STATE_AFTER"] == "idle", (run.stdout, logs)
    assert "cyborg: process music exited (-9)" in netns.output("up.log"), logs
    (composed,) = _module_processes(netns)  # idle and the controller: still running
    assert "ros2 node idle,controller" in composed
    print(run.stdout)  # the reaction, for the record (-s)
