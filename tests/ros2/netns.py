"""Running ROS 2 processes for the tests: the ROS 2 env's interpreter, in a private network
namespace (`unshare -n`, loopback up), so DDS traffic never leaves this machine.

Everything started here runs under one `unshare` process per test: killing its process
group at the end leaves nothing behind. ROS 2 missing is a skip, except with CI=true,
where it is a failure.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]


def ros2_python() -> str | None:
    """The ROS 2 interpreter, or None when ROS 2 is not set up here."""
    from cyborg.launch.ros2 import ros2_python as find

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
    env = dict(os.environ)
    env.update(
        CYBORG_HOME=str(home),
        # not src/: its ROS 1 cyborg_controller would shadow the ROS 2 one (the ROS 2 env
        # imports cyborg through the main env's site directories, after its own packages)
        PYTHONPATH=str(REPO),
        ROS_LOG_DIR=str(home / "ros_log"),
        CYBORG_ROS2_PYTHON=require_ros2(),
    )
    env.pop("ROS_DOMAIN_ID", None)
    return env


class Namespace:
    """One private network namespace (loopback up) holding the processes of a test.

    A `sleep` started with `unshare -n` holds the namespace; `start`/`run` enter it with
    `nsenter`, so every process of the test sees the others and nothing else."""

    def __init__(self, home: Path) -> None:
        self.home = home
        self.env = environment(home)
        self.procs: list[subprocess.Popen[str]] = []
        self.holder = subprocess.Popen(
            ["unshare", "-n", "sh", "-c", "ip link set lo up && touch \"$0\" && exec sleep 3600",
             str(home / "netns.ready")],
            start_new_session=True,
            text=True,
        )  # fmt: skip
        deadline = time.monotonic() + 10.0
        while not (home / "netns.ready").exists():
            if self.holder.poll() is not None or time.monotonic() > deadline:
                raise AssertionError("the private network namespace did not come up")
            time.sleep(0.02)

    def _enter(self, argv: Sequence[str]) -> list[str]:
        return ["nsenter", f"--net=/proc/{self.holder.pid}/ns/net", "--", *argv]

    def start(self, argv: Sequence[str], log: str) -> subprocess.Popen[str]:
        """Start `argv` inside the namespace; its output goes to `log` in the home folder."""
        out = (self.home / log).open("w")
        proc = subprocess.Popen(
            self._enter(argv),
            env=self.env,
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self.procs.append(proc)
        return proc

    def output(self, log: str) -> str:
        return (self.home / log).read_text(errors="replace")

    def run(self, argv: Sequence[str], timeout: float) -> subprocess.CompletedProcess[str]:
        """Run `argv` to its end inside the namespace."""
        proc = subprocess.Popen(
            self._enter(argv),
            env=self.env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        self.procs.append(proc)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            stop(proc)
            out, err = proc.communicate()
            raise AssertionError(f"{argv} timed out after {timeout} s:\n{err[-3000:]}") from None
        return subprocess.CompletedProcess(list(argv), proc.returncode, out, err)

    def members(self) -> list[str]:
        """Command lines of the processes in the namespace, but its holder."""
        ours = os.readlink(f"/proc/{self.holder.pid}/ns/net")
        found = []
        for entry in Path("/proc").iterdir():
            if not entry.name.isdigit() or int(entry.name) == self.holder.pid:
                continue
            try:
                if os.readlink(entry / "ns" / "net") != ours:
                    continue
                found.append((entry / "cmdline").read_bytes().replace(b"\0", b" ").decode())
            except OSError:
                continue  # gone meanwhile, or not ours to read
        return found

    def close(self) -> None:
        for proc in reversed(self.procs):
            stop(proc)
        stop(self.holder)  # type: ignore[arg-type]


def stop(proc: subprocess.Popen[str], grace: float = 5.0) -> None:
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=grace)
        except ProcessLookupError:
            pass
    # the group may outlive its leader: make sure nothing of it is left
    deadline = time.monotonic() + grace
    while _group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    if _group_alive(proc.pid):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def namespace(tmp_path: Path) -> Iterator[Namespace]:
    """Body of a test module's `netns` fixture: a namespace, closed (every process gone)
    after the test."""
    require_ros2()
    space = Namespace(tmp_path)
    yield space
    space.close()


def python_argv(script: str, *args: str) -> list[str]:
    return [require_ros2(), str(HERE / script), *args]


def cyborg_argv(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]
