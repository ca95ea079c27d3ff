"""Fixtures of the ROS suite: a real rosmaster on a free port, this process as a ROS node,
and peer nodes as separate processes.

ROS missing: the suite skips with the reason, except in CI (`CI=true`) where it
fails. Every wait has a timeout; processes are stopped with SIGTERM to their
process group (SIGKILL after a grace period).
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.middleware.ros1.build.generated import python_dir

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]


def _ros_missing() -> str | None:
    try:
        import actionlib  # noqa: F401
        import rosgraph  # noqa: F401
        import rospy  # noqa: F401
    except ImportError as exc:
        return f"ROS 1 is not installed ({exc.name} missing; see docs/ros.md for apt-get)"
    from shutil import which

    if which("rosmaster") is None:
        return "rosmaster is not on PATH (apt-get install python3-rosmaster)"
    return None


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    reason = _ros_missing()
    if reason is None:
        return
    in_ci = os.environ.get("CI", "").lower() == "true"
    for item in items:
        if HERE in Path(str(item.fspath)).parents:
            if in_ci:  # a missing ROS is a failure in CI, not a skip
                item.stash[_MISSING_IN_CI] = reason
            else:
                item.add_marker(pytest.mark.skip(reason=reason))


_MISSING_IN_CI = pytest.StashKey[str]()


def pytest_runtest_setup(item: pytest.Item) -> None:
    reason = item.stash.get(_MISSING_IN_CI, None)
    if reason is not None:
        pytest.fail(f"CI=true but {reason}", pytrace=False)


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def stop_group(proc: subprocess.Popen[bytes], grace: float = 5.0) -> None:
    """SIGTERM the process group, SIGKILL it if it does not end within `grace`."""
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    try:
        proc.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=grace)


def ros_env(uri: str, tmp: Path) -> dict[str, str]:
    env = dict(os.environ)
    env.update(
        ROS_MASTER_URI=uri,
        ROS_HOME=str(tmp / "ros_home"),
        ROS_LOG_DIR=str(tmp / "ros_log"),
        ROS_PACKAGE_PATH=str(REPO / "ros"),
        ROS_HOSTNAME="localhost",
        # the generated cyborg_controller classes as `cyborg ros env` puts them on the path
        PYTHONPATH=os.pathsep.join([str(REPO / "src"), str(REPO), str(python_dir())]),
        CYBORG_HOME=str(tmp / "cyborg_home"),
    )
    return env


@pytest.fixture(scope="session")
def ros_tmp(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("ros")


@pytest.fixture(scope="session")
def master(ros_tmp: Path) -> Iterator[str]:
    """A real `rosmaster --core` on a free port; its URI."""
    import rosgraph

    port = free_port()
    uri = f"http://localhost:{port}"
    proc = subprocess.Popen(
        ["rosmaster", "--core", "-p", str(port)],
        env=ros_env(uri, ros_tmp),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + 10.0
    while not rosgraph.is_master_online(uri):
        if proc.poll() is not None or time.monotonic() > deadline:
            stop_group(proc)
            pytest.fail(f"rosmaster did not start on port {port}")
        time.sleep(0.05)
    yield uri
    stop_group(proc)


@pytest.fixture(scope="session")
def ros(master: str, ros_tmp: Path) -> Iterator[object]:
    """This test process as the ROS node /cyborg_test (rospy allows one node per process)."""
    from cyborg.middleware.ros1.node import RosProcess

    for key, value in ros_env(master, ros_tmp).items():
        if key.startswith("ROS_"):
            os.environ[key] = value
    process = RosProcess("cyborg_test", master_uri=master, sim_time=False)
    yield process
    process.shutdown()


class Peer:
    """A node in a separate process; stopped (process group SIGTERM) at teardown."""

    def __init__(self, argv: list[str], env: dict[str, str], log: Path) -> None:
        self.log = log
        self._out = log.open("wb")
        self.proc = subprocess.Popen(
            argv, env=env, stdout=self._out, stderr=subprocess.STDOUT, start_new_session=True
        )

    def stop(self) -> None:
        stop_group(self.proc)
        self._out.close()

    def output(self) -> str:
        self._out.flush()
        return self.log.read_text(errors="replace")


@pytest.fixture
def peers(master: str, ros_tmp: Path, tmp_path: Path) -> Iterator[object]:
    """Start peer processes: `peers.start(kind, *args)` runs tests/ros/peers.py KIND."""
    started: list[Peer] = []

    class Starter:
        def start(self, *args: str) -> Peer:
            argv = [sys.executable, str(HERE / "peers.py"), *args]
            peer = Peer(argv, ros_env(master, ros_tmp), tmp_path / f"peer{len(started)}.log")
            started.append(peer)
            return peer

        def command(self, argv: list[str]) -> Peer:
            peer = Peer(argv, ros_env(master, ros_tmp), tmp_path / f"peer{len(started)}.log")
            started.append(peer)
            return peer

    yield Starter()
    for peer in reversed(started):
        peer.stop()
