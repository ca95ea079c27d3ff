"""`cyborg dashboard --ros2` attached to a `cyborg ros2 up` system, in a private network
namespace; the test's websocket client runs in the same namespace."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import HERE, Namespace, cyborg_argv, namespace


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


@pytest.mark.timeout(240)
def test_the_dashboard_shows_and_commands_a_ros2_system(netns: Namespace) -> None:
    netns.start(cyborg_argv("ros2", "up", "--modules", "controller,idle,music"), "up.log")
    netns.start(cyborg_argv("dashboard", "--ros2", "--port", "8765"), "dashboard.log")
    # what the ROS 2 controller itself announces, to tell it from any other system
    echo = netns.start(
        cyborg_argv("ros2", "echo", "/cyborg_controller/state_change", "--timeout", "200"),
        "echo.log",
    )
    run = netns.run(
        [sys.executable, str(HERE / "dashboard_client.py"), "ws://127.0.0.1:8765/ws"], 200
    )
    logs = netns.output("dashboard.log")[-2000:] + netns.output("up.log")[-2000:]
    assert run.returncode == 0, run.stderr[-3000:] + logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["TYPE"] == "snapshot", logs
    assert seen["STATE"] == "idle", logs  # the controller's live state, over ROS 2
    assert seen["GRAPH"] == "True"
    assert seen["COMMANDED"] == "idle -> music", logs  # its event reached the controller
    assert "dashboard: http://127.0.0.1:8765" in netns.output("dashboard.log")
    deadline = time.monotonic() + 20
    while "music" not in netns.output("echo.log") and time.monotonic() < deadline:
        time.sleep(0.1)
    assert "music" in netns.output("echo.log"), netns.output("echo.log")  # on ROS 2
    assert echo.poll() is None


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (["--domain-id", "3"], "cyborg: error: --domain-id is for ROS 2: give --ros2 too"),
        (["--ros2", "--domain-id", "300"], "cyborg: error: --domain-id must be 0-232, got 300"),
    ],
)
def test_a_wrong_domain_id_is_one_line(args: list[str], line: str) -> None:
    import subprocess

    run = subprocess.run(
        cyborg_argv("dashboard", *args), capture_output=True, text=True, timeout=60, check=False
    )
    assert run.returncode == 1
    assert run.stderr.strip() == line
