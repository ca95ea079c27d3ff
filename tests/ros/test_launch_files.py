"""`roslaunch cyborg_controller controller.launch`, the thesis's command, starts the system."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.ros.conftest import REPO, free_port, ros_env, stop_group

pytestmark = pytest.mark.ros


@pytest.mark.timeout(300)
def test_roslaunch_controller_launch_starts_the_system(ros_tmp: Path, tmp_path: Path) -> None:
    import rosgraph

    from cyborg.launch.catalog import MODULES
    from cyborg.middleware.ros1.build.overlay import build_overlay

    uri = f"http://localhost:{free_port()}"
    env = ros_env(uri, ros_tmp)
    env["CYBORG_HOME"] = str(tmp_path / "home")
    env["ROS_PACKAGE_PATH"] = str(build_overlay(tmp_path / "overlay", REPO))
    port = uri.rsplit(":", 1)[1]
    core = subprocess.Popen(
        ["rosmaster", "--core", "-p", port], env=env, start_new_session=True,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    launch = None
    try:
        deadline = time.monotonic() + 10.0
        while not rosgraph.is_master_online(uri):
            assert core.poll() is None and time.monotonic() < deadline, "rosmaster did not start"
            time.sleep(0.05)
        launch = subprocess.Popen(
            ["roslaunch", "cyborg_controller", "controller.launch"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
        echo = subprocess.Popen(
            [sys.executable, "/usr/bin/rostopic", "echo", "-n", "1",
             "/cyborg_controller/state_change"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            start_new_session=True,
        )  # fmt: skip
        deadline = time.monotonic() + 180.0
        while echo.poll() is None and launch.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        stop_group(echo)  # type: ignore[arg-type]
        assert launch.poll() is None, launch.communicate()[0].decode(errors="replace")[-2000:]
        assert 'to_system_state: "idle"' in (echo.stdout.read() if echo.stdout else "")
        master = rosgraph.Master("/cyborg_test_probe", master_uri=uri)
        wanted = {f"/{spec.node_name}" for spec in MODULES.values() if spec.default}
        nodes: set[str] = set()
        deadline = time.monotonic() + 60.0
        while not wanted <= nodes and time.monotonic() < deadline:
            state = master.getSystemState()
            nodes = {n for kind in state for _, names in kind for n in names}
            time.sleep(0.2)
        assert wanted <= nodes, f"missing: {sorted(wanted - nodes)}"
        launch.send_signal(signal.SIGINT)
        out, _ = launch.communicate(timeout=60)
        assert launch.returncode == 0, out.decode(errors="replace")[-2000:]
    finally:
        if launch is not None:
            stop_group(launch)  # type: ignore[arg-type]
        stop_group(core)


def test_controller_launch_passes_the_thesis_profile_to_the_nodes(tmp_path: Path) -> None:
    from cyborg.middleware.ros1.build.overlay import build_overlay

    overlay = build_overlay(tmp_path / "overlay", REPO)
    env = dict(ros_env("http://localhost:1", tmp_path), ROS_PACKAGE_PATH=str(overlay))
    for node in ("cyborg_controller", "cyborg_navigation", "cyborg_joke"):
        args = subprocess.run(
            ["roslaunch", "--args", f"/{node}", "cyborg_controller", "controller.launch",
             "profile:=thesis"],
            env=env, capture_output=True, text=True, timeout=60, check=False,
        )  # fmt: skip
        assert args.returncode == 0, args.stderr
        assert "--profile thesis" in args.stdout, (node, args.stdout)
