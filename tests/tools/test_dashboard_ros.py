"""`cyborg dashboard` on ROS 1: the bridge as its own node, next to the real controller node.

A rosmaster on a free port, `cyborg ros node controller` and `cyborg dashboard`
as separate processes; the test talks to the dashboard's websocket only.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import websockets.sync.client

from cyborg.tools.console.app import fetch_secret

REPO = Path(__file__).resolve().parents[2]

try:
    import rosgraph
    import rospy  # noqa: F401
except ImportError:
    pytest.skip("needs ROS 1 (rospy, rosmaster); see docs/ros.md", allow_module_level=True)
if shutil.which("rosmaster") is None:
    pytest.skip("needs ROS 1: rosmaster on PATH", allow_module_level=True)


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)


def ros_env(tmp_path: Path, uri: str) -> dict[str, str]:
    """The environment of a test's ROS 1 processes: its own master, homes and logs."""
    return dict(
        os.environ,
        ROS_MASTER_URI=uri,
        ROS_HOME=str(tmp_path / "ros_home"),
        ROS_LOG_DIR=str(tmp_path / "ros_log"),
        ROS_HOSTNAME="localhost",
        CYBORG_HOME=str(tmp_path / "home"),
    )


def starter(
    env: dict[str, str], procs: list[subprocess.Popen[bytes]]
) -> Callable[[list[str]], subprocess.Popen[bytes]]:
    """`start(argv)`: a process in its own session with `env`, kept in `procs` to stop."""

    def start(args: list[str]) -> subprocess.Popen[bytes]:
        proc = subprocess.Popen(
            args,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            cwd=REPO,
        )
        procs.append(proc)
        return proc

    return start


@pytest.fixture
def ros_system(tmp_path: Path) -> Iterator[dict[str, Any]]:
    import rosgraph

    master_port, dash_port = free_port(), free_port()
    uri = f"http://localhost:{master_port}"
    env = ros_env(tmp_path, uri)
    cyborg = [sys.executable, "-m", "cyborg.cli.main"]
    procs: list[subprocess.Popen[bytes]] = []
    start = starter(env, procs)

    try:
        start(["rosmaster", "--core", "-p", str(master_port)])
        deadline = time.monotonic() + 10
        while not rosgraph.is_master_online(uri):
            assert time.monotonic() < deadline, "rosmaster did not start"
            time.sleep(0.1)
        start([*cyborg, "ros", "node", "controller"])
        dash = start([*cyborg, "dashboard", "--port", str(dash_port)])
        assert dash.stdout is not None
        line = dash.stdout.readline().decode()
        found = f"cyborg: attaching to the ROS 1 system at {uri} (from ROS_MASTER_URI)"
        assert line.startswith(found), line  # it says how it found the master
        line = dash.stdout.readline().decode()
        assert line.startswith("dashboard: http://127.0.0.1:"), line
        yield {"ws": f"ws://127.0.0.1:{dash_port}/ws"}
    finally:
        for proc in reversed(procs):
            stop(proc)


def test_dashboard_follows_and_commands_the_controller_on_ros(ros_system: Any) -> None:
    secret = fetch_secret(ros_system["ws"])  # as `cyborg console` does
    headers = {"Authorization": f"Bearer {secret}"}
    with websockets.sync.client.connect(ros_system["ws"], additional_headers=headers) as ws:
        snapshot = json.loads(ws.recv(timeout=10))
        assert snapshot["type"] == "snapshot"
        assert snapshot["data"]["graph"]["svg"]  # the behaviour came from the default file
        state = snapshot["data"]["state"]["current"]
        deadline = time.monotonic() + 20
        while state != "idle":  # the controller's latched state_change
            assert time.monotonic() < deadline, "never saw the controller's state"
            message = json.loads(ws.recv(timeout=20))
            for kind, data in message.get("items", []):
                if kind == "state":
                    state = data["current"]
        # ROS drops what is published before the subscriber has connected to the bridge's
        # publisher (no latching on register_event), so the event is sent again until it lands
        deadline = time.monotonic() + 30
        next_send = 0.0
        while state != "music":
            assert time.monotonic() < deadline, "the event sent from the dashboard had no effect"
            if time.monotonic() >= next_send:
                ws.send(json.dumps({"cmd": "event", "name": "music_play"}))
                next_send = time.monotonic() + 2.0
            try:
                message = json.loads(ws.recv(timeout=0.5))
            except TimeoutError:
                continue
            for kind, data in message.get("items", []):
                if kind == "state":
                    # the latched initial entry may arrive twice (state_change and
                    # transition are separate topics); the step that matters is idle -> music
                    state = data["current"]
                    if state == "music":
                        assert data["previous"] == "idle"


def test_dashboard_and_console_find_the_system_ros_up_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """No ROS_MASTER_URI anywhere: `cyborg dashboard` attaches to the system `cyborg ros up`
    announced (and says so), and `cyborg console` finds that dashboard by its run file."""
    from cyborg.cli.tools_commands import _running_dashboard

    uri, dash_port = f"http://localhost:{free_port()}", free_port()
    env = ros_env(tmp_path, uri)
    del env["ROS_MASTER_URI"]
    cyborg = [sys.executable, "-m", "cyborg.cli.main"]
    procs: list[subprocess.Popen[bytes]] = []
    start = starter(env, procs)
    try:
        up = start([*cyborg, "ros", "up", "--master", uri, "--modules", "emotion,idle,controller"])
        assert up.stdout is not None
        while "nodes on" not in (line := up.stdout.readline().decode()):
            assert line, "ros up ended before its nodes started"
        dash = start([*cyborg, "dashboard", "--port", str(dash_port)])
        assert dash.stdout is not None
        found = dash.stdout.readline().decode()
        assert f"cyborg: attaching to the ROS 1 system at {uri} (from " in found, found
        served = dash.stdout.readline().decode()
        assert served.startswith(f"dashboard: http://127.0.0.1:{dash_port}/"), served
        monkeypatch.setenv("CYBORG_HOME", env["CYBORG_HOME"])
        ws_url, token = _running_dashboard(None)
        assert (ws_url, token) == (f"ws://127.0.0.1:{dash_port}/ws", None)
        assert "attaching to the dashboard at" in capsys.readouterr().out
        headers = {"Authorization": f"Bearer {fetch_secret(ws_url)}"}
        with websockets.sync.client.connect(ws_url, additional_headers=headers) as ws:
            assert json.loads(ws.recv(timeout=10))["type"] == "snapshot"
            deadline = time.monotonic() + 20
            nodes: set[str] = set()
            while "/cyborg_dashboard" not in nodes:  # the bridge is a node of that master
                assert time.monotonic() < deadline, f"nodes of {uri}: {nodes}"
                time.sleep(0.2)
                publishers = rosgraph.Master("/probe", master_uri=uri).getSystemState()[0]
                nodes = {n for _, names in publishers for n in names}
        stop(dash)
        assert _running_dashboard(None) == ("ws://127.0.0.1:8765/ws", None)  # gone: default
    finally:
        for proc in reversed(procs):
            stop(proc)
