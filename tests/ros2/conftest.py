"""Fixtures of the ROS 2 suite: the ROS 2 env (made once per session by `ensure()`, cached
across sessions in `cyborg.middleware.ros2.env.venv_dir()`), and running commands in a private
network namespace so that no DDS traffic leaves this machine's loopback.

ROS 2 cannot be set up (no compiler, no wheels, no namespaces): the tests that need it skip
with the reason, except in CI (`CI=true`) where they fail.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest

from cyborg.middleware.ros2 import env as ros2env

HERE = Path(__file__).resolve().parent
IN_CI = os.environ.get("CI", "").lower() == "true"


def missing(reason: str) -> None:
    """Skip for `reason`, or fail in CI where a missing ROS 2 is a failure."""
    if IN_CI:
        pytest.fail(f"CI=true but {reason}", pytrace=False)
    pytest.skip(reason)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    # the first test that asks for the env may have to build it: minutes on a cold, busy
    # machine (CI builds it before the tests, so there it is a check)
    for item in items:
        if "ros2_env" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.timeout(900))


@dataclass(frozen=True)
class Ros2Env:
    venv: Path
    python: Path

    def run(
        self,
        code: str,
        *args: str,
        netns: bool = False,
        timeout: float = 120,
        env: dict[str, str] | None = None,
    ) -> subprocess.CompletedProcess[str]:
        """Run Python `code` with the ROS 2 env's interpreter (in a private netns if asked);
        `env` defaults to `ros2env.process_env()`."""
        cmd = [str(self.python), "-c", code, *args]
        env = ros2env.process_env() if env is None else env
        if netns:
            return run_in_netns(cmd, timeout=timeout, env=env)
        return subprocess.run(
            cmd, capture_output=True, text=True, timeout=timeout, env=env, check=False
        )


@pytest.fixture(scope="session")
def ros2_env() -> Ros2Env:
    """The ROS 2 env, made and built once per session (a no-op when the cache is current)."""
    try:
        ros2env.ensure()
    except ros2env.Ros2SetupError as exc:
        missing("ROS 2 cannot be set up: " + "; ".join(exc.problems))
    ready, detail = ros2env.status()
    if not ready:
        missing(detail)
    return Ros2Env(venv=ros2env.venv_dir(), python=ros2env.python())


def _ip() -> str | None:
    return shutil.which("ip") or next(
        (p for p in ("/usr/sbin/ip", "/sbin/ip") if Path(p).is_file()), None
    )


def netns_argv() -> list[str]:
    """The argv prefix that runs a command in a new network namespace with only `lo`, up.

    As root (CI) a plain `unshare -n`; otherwise `unshare -rn` (a user namespace), where the
    kernel allows it. Every process the command starts stays in that namespace.
    """
    unshare, ip = shutil.which("unshare"), _ip()
    if unshare is None or ip is None:
        missing("unshare or ip not found (apt-get install util-linux iproute2)")
    flags = "-n" if os.geteuid() == 0 else "-rn"
    assert unshare is not None and ip is not None
    return [unshare, flags, "--", "sh", "-c", f'{ip} link set lo up && exec "$@"', "netns"]


def run_in_netns(
    cmd: Sequence[str],
    *,
    timeout: float = 120,
    env: dict[str, str] | None = None,
    cwd: Path | None = None,
) -> subprocess.CompletedProcess[str]:
    """Run `cmd` (and all it starts) in a private network namespace; output captured;
    `env` defaults to `ros2env.process_env()`."""
    env = ros2env.process_env() if env is None else env
    probe = subprocess.run(
        [*netns_argv(), "true"], capture_output=True, text=True, timeout=30, check=False
    )
    if probe.returncode != 0:
        missing(f"cannot make a network namespace: {probe.stderr.strip()}")
    return subprocess.run(
        [*netns_argv(), *cmd],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
        cwd=cwd,
        check=False,
    )
