"""Issue 14's listening scenarios with every module its own ROS 1 process, on simulated time."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from tests.ros.conftest import free_port, ros_env
from tests.scenario_report import why

pytestmark = pytest.mark.ros


def _scenario(name: str, ros_tmp: Path, tmp_path: Path, speed: float) -> dict[str, Any]:
    uri = f"http://localhost:{free_port()}"
    env = ros_env(uri, ros_tmp)
    env["CYBORG_HOME"] = str(tmp_path / "home")
    argv = [sys.executable, "-m", "cyborg.cli.main", "scenario", name, "--ros"]
    run = subprocess.run(
        [*argv, "--master", uri, "--json", "--speed", str(speed)],
        env=env, capture_output=True, text=True, timeout=400, check=False,
    )  # fmt: skip
    assert run.stdout.strip(), run.stderr[-2000:]
    result: dict[str, Any] = json.loads(run.stdout)
    assert result["passed"], why(result, run.stderr, 2000)
    assert run.returncode == 0
    return result


@pytest.mark.timeout(450)
def test_a_stop_mid_trip_over_ros(ros_tmp: Path, tmp_path: Path) -> None:
    # at 2x: 0.5 s of simulated time is 250 ms of wall time for three processes' hops
    result = _scenario("STOP", ros_tmp, tmp_path, 2.0)
    stops = [r for r in result["trace"] if r["kind"] == "state" and r["event"] == "stop"]
    assert stops and stops[0]["sender"] == "cyborg_conversation"  # from another process


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(450)
@pytest.mark.parametrize("name", ["LISTEN", "SELFIE", "WANDER_END", "MUSIC_CMD"])
def test_the_conversation_scenarios_over_ros(name: str, ros_tmp: Path, tmp_path: Path) -> None:
    result = _scenario(name, ros_tmp, tmp_path, 4.0)
    senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
    assert {"cyborg_conversation", "cyborg_navigation"} & senders  # other processes


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(450)
@pytest.mark.parametrize("name", ["CHANGE_OF_MIND", "NEVER_MIND", "ON_THE_WAY"])
def test_listening_on_the_way_over_ros(name: str, ros_tmp: Path, tmp_path: Path) -> None:
    # at 2x: a change of mind crosses four processes before the new goal reaches the base
    result = _scenario(name, ros_tmp, tmp_path, 2.0)
    senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
    assert "cyborg_navigation" in senders  # the trip's events came from another process


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(450)
@pytest.mark.parametrize("name", ["ABOUT_ITSELF", "OFFER_REQUEST", "COOL_DOWN", "STAY"])
def test_issue_28s_conversation_scenarios_over_ros(
    name: str, ros_tmp: Path, tmp_path: Path
) -> None:
    result = _scenario(name, ros_tmp, tmp_path, 2.0)
    senders = {r.get("sender") for r in result["trace"] if r["kind"] == "state"}
    assert {"cyborg_conversation", "cyborg_navigation"} & senders  # other processes
