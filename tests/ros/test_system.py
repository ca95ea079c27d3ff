"""Modules as separate ROS processes: `cyborg ros up`, `rostopic echo`, the plain-rospy example."""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo
from tests.greeter_walk import FREE_TO_TALK
from tests.ros.conftest import REPO, free_port, ros_env, stop_group
from tests.scenario_report import why

pytestmark = pytest.mark.ros
STATE_CHANGE = "/cyborg_controller/state_change"
GREETER = REPO / "examples" / "plain_rospy_module"


def cyborg(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]


class Listener:
    """This test process's ears on a running system: state changes and speech requests;
    `say(text)` speaks to the robot once the controller is in idle and hears it."""

    def __init__(self, ros: Any) -> None:
        self.ros = ros
        self.states: list[SystemState] = []
        self.spoken: list[tuple[str, MessageInfo]] = []
        node = ros.node
        self._subs = [
            node.subscribe(STATE_CHANGE, SystemState, lambda m, i: self.states.append(m)),
            node.subscribe(
                "/cyborg_text_to_speech/text_to_speech",
                String,
                lambda m, i: self.spoken.append((m.data, i)),
            ),
        ]
        self._say = node.publisher("/text_from_speech", String)

    def say(self, text: str) -> None:
        ros = self.ros
        assert ros.run_until(lambda: any(s.to_system_state == "idle" for s in self.states), 30.0)
        assert ros.run_until(lambda: self._say.subscriber_count() > 0, 10.0)
        ros.run_for(0.5)  # the module's own subscription to the controller
        self._say.publish(String(text))

    def __enter__(self) -> Listener:
        return self

    def __exit__(self, *exc: object) -> None:
        for sub in self._subs:
            sub.close()
        self._say.close()


def test_the_plain_rospy_module_plugs_in_with_its_fragment(ros: Any, peers: Any) -> None:
    """The default behaviour, unedited, plus the greeter's fragment (`--add`); the short
    form (controller and idle only) of the whole-system test below."""
    peers.command(cyborg("ros", "node", "idle"))
    peers.command([sys.executable, str(GREETER / "greeter.py"), "_duration:=0.3"])
    peers.command(cyborg("ros", "node", "controller", "--add", str(GREETER / "greeter.yaml")))
    with Listener(ros) as heard:
        states, spoken = heard.states, heard.spoken
        heard.say("Good morning, robot")
        assert ros.run_until(lambda: any(s.to_system_state == "greeter" for s in states), 10.0)
        entered = next(s for s in states if s.to_system_state == "greeter")
        assert (entered.event, entered.from_system_state) == ("greeter_greet", "idle")
        assert ros.run_until(
            lambda: any(
                s.from_system_state == "greeter" and s.event == "succeeded" for s in states
            ),
            10.0,
        ), states
        assert states[-1].to_system_state == "conversation"  # the greeter talks on
        assert spoken and spoken[0][1].sender == "/cyborg_greeter"
        assert spoken[0][0] == "Hello, nice to meet you."


def _wait_for_line(log: Path, words: str, proc: subprocess.Popen[bytes]) -> None:
    """Until `words` appear in `log` (a rospy node started before the master is up fails:
    its private parameters cannot be set)."""
    deadline = time.monotonic() + 120
    while words not in log.read_text(errors="replace"):
        assert proc.poll() is None and time.monotonic() < deadline, log.read_text()[-3000:]
        time.sleep(0.2)


def _ros_env_exports(env: dict[str, str]) -> dict[str, str]:
    """What `eval "$(cyborg ros env)"` sets, run from a shell whose PYTHONPATH does not
    hold the generated message classes yet (so the plain rospy module finds them only
    through what the README says to do)."""
    from cyborg.middleware.ros1.build.generated import python_dir

    base = dict(env)
    base["PYTHONPATH"] = os.pathsep.join(
        p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p != str(python_dir())
    )
    out = subprocess.run(
        cyborg("ros", "env"), env=base, capture_output=True, text=True, timeout=60, check=True
    )
    exports = {}
    for line in out.stdout.splitlines():
        name, _, value = line.removeprefix("export ").partition("=")
        exports[name] = shlex.split(value)[0]
    assert set(exports) == {"ROS_PACKAGE_PATH", "PYTHONPATH"}, out.stdout
    return exports


WHOLE_SYSTEM = {
    "greeter": [
        cyborg("ros", "up", "--add", "examples/plain_rospy_module/greeter.yaml"),
        [sys.executable, "examples/plain_rospy_module/greeter.py", "_duration:=2.0"],
    ],
    "waver": [
        cyborg("ros", "up", "--add", "examples/node_api_module/waver.yaml",
               "--plugin", "cyborg_waver=examples/node_api_module/waver.py:start"),
    ],
}  # fmt: skip
"""The commands of examples/plain_rospy_module/README.md and of docs/writing-a-module.md."""


@pytest.mark.slow  # the long forms of the tests beside: 25 s to minutes of the whole system
@pytest.mark.timeout(420)
@pytest.mark.parametrize("module", ["greeter", "waver"])
def test_an_example_module_takes_the_whole_robot_as_documented(
    module: str, ros_tmp: Path, tmp_path: Path
) -> None:
    """`cyborg ros up --add FRAGMENT` (every module, motivator included) and the example
    module, as documented; the default behaviour unedited. Its state takes the robot from
    idle, from the conversation it leads to, and from wandering, and the module speaks
    through the speaker gatekeeper each time."""
    uri = f"http://localhost:{free_port()}"
    env = ros_env(uri, ros_tmp)
    env["CYBORG_HOME"] = str(tmp_path / "home")
    env.update(_ros_env_exports(env))  # the README's `eval "$(cyborg ros env)"`
    started = []
    try:
        for index, argv in enumerate(WHOLE_SYSTEM[module]):
            if index:  # as a user does: the next command once `ros up` said the nodes run
                _wait_for_line(tmp_path / "0.log", "nodes on ", started[0])
            with (tmp_path / f"{index}.log").open("wb") as out:  # the child keeps its copy
                started.append(
                    subprocess.Popen(
                        argv,
                        cwd=REPO,
                        env=env,
                        stdout=out,
                        stderr=subprocess.STDOUT,
                        start_new_session=True,
                    )
                )
        run = subprocess.run(
            [sys.executable, str(Path(__file__).parent / "system_checks.py"), module],
            cwd=REPO, env=env, capture_output=True, text=True, timeout=360, check=False,
        )  # fmt: skip
    finally:
        for proc in reversed(started):
            stop_group(proc)  # type: ignore[arg-type]
    logs = run.stderr[-2000:] + "".join(
        (tmp_path / f"{i}.log").read_text(errors="replace")[-2000:] for i in range(len(started))
    )
    assert run.returncode == 0, logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    event = f"{'greeter_greet' if module == 'greeter' else 'waver_wave'}"
    event_name, _, first = seen.get("FROM_README", "").partition(" ")
    assert (event_name, first in FREE_TO_TALK) == (event, True), (run.stdout, logs)
    for key, source in [
        ("FROM_README", first),
        ("FROM_IDLE", "idle"),
        ("FROM_CONVERSATION", "conversation"),
        ("FROM_WANDERING", "navigation_moving"),
    ]:
        assert seen.get(key) == f"{event} {source}", (run.stdout, logs)
        assert seen.get(f"{key}_SPOKEN") == "True", (run.stdout, logs)  # through the gatekeeper
        assert seen.get(f"{key}_LEFT") == "succeeded conversation", (run.stdout, logs)


def test_a_node_api_plugin_runs_as_its_own_ros_node(ros: Any, peers: Any) -> None:
    """The embedded demo's `--plugin` module, unchanged, as a ROS node next to the
    controller (with its fragment) and text-to-speech."""
    waver = REPO / "examples" / "node_api_module"
    peers.command(cyborg("ros", "node", "idle"))
    peers.command(cyborg("ros", "node", "text_to_speech"))
    peers.command(cyborg("ros", "node", f"cyborg_waver={waver / 'waver.py'}:start"))
    peers.command(cyborg("ros", "node", "controller", "--add", str(waver / "waver.yaml")))
    with Listener(ros) as heard:
        states, spoken = heard.states, heard.spoken
        heard.say("Can you wave?")
        assert ros.run_until(lambda: any(s.to_system_state == "waving" for s in states), 10.0)
        entered = next(s for s in states if s.to_system_state == "waving")
        assert (entered.event, entered.from_system_state) == ("waver_wave", "idle")
        assert ros.run_until(lambda: any(s.from_system_state == "waving" for s in states), 20.0), (
            states
        )
        left = next(s for s in states if s.from_system_state == "waving")
        assert (left.event, left.to_system_state) == ("succeeded", "conversation")
        assert ("*waves* Hello there!", "/cyborg_waver") in [(t, i.sender) for t, i in spoken]


def test_ros_up_starts_a_master_and_separate_nodes_and_stops_them_all(
    ros_tmp: Path, tmp_path: Path
) -> None:
    import rosgraph

    uri = f"http://localhost:{free_port()}"
    env = ros_env(uri, ros_tmp)
    env["CYBORG_HOME"] = str(tmp_path / "home")
    up = subprocess.Popen(
        cyborg("ros", "up", "--master", uri, "--modules", "emotion,idle,controller"),
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        master = rosgraph.Master("/cyborg_test_probe", master_uri=uri)
        wanted = {"/cyborg_controller", "/cyborg_idle", "/cyborg_emotion"}
        deadline = time.monotonic() + 40.0
        nodes: set[str] = set()
        while not wanted <= nodes:
            assert up.poll() is None, up.stdout.read() if up.stdout else ""
            assert time.monotonic() < deadline, f"nodes seen: {nodes}"
            time.sleep(0.2)
            try:
                publishers = master.getSystemState()[0]
            except Exception:  # the master is still starting
                continue
            nodes = {n for _, names in publishers for n in names}
        pids = {_pid_of(master, n) for n in wanted}
        echo = subprocess.run(
            [sys.executable, "/usr/bin/rostopic", "echo", "-n", "1",
             "/cyborg_controller/state_change"],
            env=env, capture_output=True, text=True, timeout=30, check=False,
        )  # fmt: skip
        assert 'to_system_state: "idle"' in echo.stdout, echo.stderr
        os.kill(up.pid, 15)
        assert up.wait(timeout=20) == 0
        for pid in pids:
            assert not _alive(pid), f"process {pid} outlived `ros up`"
        assert not rosgraph.is_master_online(uri)
    finally:
        stop_group(up)  # type: ignore[arg-type]


def _pid_of(master: Any, node: str) -> int:
    import xmlrpc.client

    code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode(node)).getPid("/probe")
    assert code == 1
    return int(pid)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie waiting for its reaper is gone for our purposes
    stat = Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().split()[2] != "Z"


def test_the_launch_file_starts_every_catalog_module(tmp_path: Path) -> None:
    from cyborg.launch.catalog import MODULES
    from cyborg.middleware.ros1.build.overlay import build_overlay

    overlay = build_overlay(tmp_path / "overlay", REPO)
    env = dict(os.environ, ROS_PACKAGE_PATH=str(overlay), ROS_HOME=str(tmp_path))
    listed = subprocess.run(
        ["roslaunch", "--nodes", "cyborg_controller", "cyborg.launch"],
        env=env, capture_output=True, text=True, timeout=30, check=False,
    )  # fmt: skip
    assert listed.returncode == 0, listed.stderr
    names = {line.strip() for line in listed.stdout.splitlines() if line.strip()}
    assert names == {f"/{spec.node_name}" for spec in MODULES.values() if spec.default}
    assert os.access(overlay / "cyborg_controller" / "cyborg_node", os.X_OK)


def _scenario_over_ros(
    name: str, ros_tmp: Path, tmp_path: Path, speed: float = 10.0
) -> dict[str, Any]:
    import json

    uri = f"http://localhost:{free_port()}"
    env = ros_env(uri, ros_tmp)
    env["CYBORG_HOME"] = str(tmp_path / "home")
    run = subprocess.run(
        cyborg("scenario", name, "--ros", "--master", uri, "--json", "--speed", str(speed)),
        env=env, capture_output=True, text=True, timeout=560, check=False,
    )  # fmt: skip
    assert run.stdout.strip(), run.stderr[-2000:]
    result: dict[str, Any] = json.loads(run.stdout)
    assert result["passed"], why(result, run.stderr, 2000)
    assert run.returncode == 0
    return result


def test_scenario_d_passes_over_ros(ros_tmp: Path, tmp_path: Path) -> None:
    result = _scenario_over_ros("D", ros_tmp, tmp_path)
    senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
    assert {"cyborg_motivator", "cyborg_conversation"} <= senders  # events from other processes


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(600)
# Speeds: a behaviour's limits are simulated seconds (a module gets 2 s to confirm a
# preemption), so at N times real time they shrink to 1/N in wall time, while the
# middleware's round trips stay wall time. At 5x and 10x a loaded 2-core CI machine's
# round trips came near those limits (scenario C's preemption, D's question order), so
# C and D run at 2.5x here, as A does, where every limit stays well above them: these
# tests check behaviour, and speed is `cyborg bench`'s to measure.
@pytest.mark.parametrize(("name", "speed"), [("A", 2.5), ("B", 5.0), ("C", 2.5)])
def test_the_longer_scenarios_pass_over_ros(
    name: str, speed: float, ros_tmp: Path, tmp_path: Path
) -> None:
    # at half speed: at 10x A ran out of simulated time once (docs/ros.md), B missed steps once.
    # A at a quarter: in CI its command ("go to entrance 2", said in idle) was understood
    # after the motivator had started music (a race in simulated time between processes);
    # at 2.5x every hop costs half as many simulated seconds
    _scenario_over_ros(name, ros_tmp, tmp_path, speed)
