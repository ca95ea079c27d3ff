"""Running ROS 2 processes for the tests: the ROS 2 env's interpreter, in a private network
namespace (`unshare -n`, loopback up), so DDS traffic never leaves this machine.

Everything started here runs under one `unshare` process per test: killing its process
group at the end leaves nothing behind. ROS 2 missing is a skip, except with CI=true,
where it is a failure.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.middleware.ros2 import env as ros2env
from tests.netns_hosts import Host, holder

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]


def ros2_python() -> str | None:
    """The ROS 2 interpreter, or None when ROS 2 is not set up here."""
    from cyborg.middleware.ros2.system import ros2_python as find

    python = find()
    probe = subprocess.run(
        [python, "-c", "import rclpy.action, cyborg_controller.action, nav2_msgs.action"],
        capture_output=True,
        timeout=120,
        check=False,
    )
    return python if probe.returncode == 0 else None


def missing_reason() -> str | None:
    if shutil.which("unshare") is None or shutil.which("ip") is None:
        return "unshare/ip missing (util-linux, iproute2): no private network namespace"
    if os.geteuid() != 0:
        return "not root: cannot make a private network namespace"
    if ros2_python() is None:
        return "ROS 2 is not set up (run `cyborg ros2 setup`)"
    return None


def require_ros2() -> str:
    """The ROS 2 interpreter; skips (fails with CI=true) when ROS 2 is not usable."""
    reason = missing_reason()
    if reason is not None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true but {reason}", pytrace=False)
        pytest.skip(reason)
    python = ros2_python()
    assert python is not None
    return python


def environment(home: Path) -> dict[str, str]:
    # what cyborg gives a ROS 2 process (its DDS profile, this checkout's site), and the
    # repository for `tests` (not src/: the ROS 2 env imports cyborg through the main
    # env's site directories, after its own packages)
    env = ros2env.process_env(os.environ)
    env.update(
        CYBORG_HOME=str(home),
        PYTHONPATH=str(REPO),
        ROS_LOG_DIR=str(home / "ros_log"),
        CYBORG_ROS2_PYTHON=require_ros2(),
    )
    env.pop("ROS_DOMAIN_ID", None)
    # an earlier ROS 1 test in this process may have set it (a rospy node does): a tool
    # started here would attach to that master instead of the namespace's ROS 2 system
    env.pop("ROS_MASTER_URI", None)
    return env


Namespace = Host
"""One private network namespace (loopback up) holding the processes of a test: a host
of `tests.netns_hosts` with no link but loopback, so every process of the test sees the
others and nothing else."""


def open_namespace(home: Path) -> Namespace:
    return Namespace("ros2", "127.0.0.1", home, environment(home), holder(home / "netns.ready"))


def namespace(tmp_path: Path) -> Iterator[Namespace]:
    """Body of a test module's `netns` fixture: a namespace, closed (every process gone)
    after the test."""
    require_ros2()
    space = open_namespace(tmp_path)
    yield space
    space.close()


def python_argv(script: str, *args: str) -> list[str]:
    return [require_ros2(), str(HERE / script), *args]


def cyborg_argv(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]
