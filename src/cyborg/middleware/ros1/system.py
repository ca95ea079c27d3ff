"""ROS 1 for the process launcher and the process scenarios (`cyborg ros up|node|scenario`).

Starts a master when none answers at the URI (`rosmaster --core`), points the
children at it and at the package overlay, sets `/use_sim_time` on the
parameter server, runs each module as `cyborg ros node NAME` and the clock as
`cyborg ros clock`. The node API itself is `cyborg.middleware.ros1`.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.launch.processes import NodeProcess, spawn, stop_group
from cyborg.names import CLOCK
from cyborg.node.api import Publisher

log = logging.getLogger("cyborg.ros.launcher")
DEFAULT_MASTER = "http://localhost:11311"


def overlay_dir() -> Path:
    """Where `ros up` and `ros env` keep the ROS package overlay."""
    return home_dir() / "ros_overlay"


class Ros1Middleware:
    label = "ROS 1"
    composes = False

    def __init__(self, master_uri: str | None = None, python: str = sys.executable) -> None:
        self.uri = master_uri or os.environ.get("ROS_MASTER_URI") or DEFAULT_MASTER
        self.python = python
        self.master: subprocess.Popen[bytes] | None = None

    @property
    def address(self) -> str:
        return f"ROS 1, master {self.uri}"

    @property
    def run_info(self) -> dict[str, Any]:
        return {"middleware": "ros1", "master_uri": self.uri}

    def check(self) -> None:
        from cyborg.middleware.ros1.node import ros_installed

        if not ros_installed():
            raise CyborgError("ROS 1 is not installed here; see docs/ros.md for apt-get install")

    def prepare(self, env: dict[str, str]) -> None:
        from cyborg.middleware.ros1.build.overlay import build_overlay, package_path

        env["ROS_MASTER_URI"] = self.uri
        env["ROS_PACKAGE_PATH"] = package_path(build_overlay(overlay_dir()))

    def start_infrastructure(self, env: dict[str, str], timeout: float = 10.0) -> None:
        from cyborg.middleware.ros1.node import master_online

        if master_online(self.uri):
            log.info("using the master at %s", self.uri)
            return
        parsed = urlparse(self.uri)
        if parsed.hostname not in ("localhost", "127.0.0.1", os.uname().nodename):
            raise CyborgError(
                f"no ROS master answers at {self.uri} (not this machine: start it there)"
            )
        self.master = spawn(
            ["rosmaster", "--core", "-p", str(parsed.port or 11311)], env, quiet=True
        )
        deadline = time.monotonic() + timeout
        while not master_online(self.uri):
            if self.master.poll() is not None or time.monotonic() > deadline:
                self.stop_infrastructure()
                raise CyborgError(f"rosmaster did not start at {self.uri}")
            time.sleep(0.05)
        log.info("started a master at %s", self.uri)

    def stop_infrastructure(self) -> None:
        if self.master is not None:
            stop_group(self.master)
            self.master = None

    def _master(self, caller: str = "/cyborg_launcher") -> Any:
        import rosgraph

        return rosgraph.Master(caller, master_uri=self.uri)

    def set_sim_time(self, on: bool, env: dict[str, str]) -> None:
        self._master().setParam("/use_sim_time", on)

    def module_argv(self, module: str, node_args: Sequence[str]) -> list[str]:
        return [self.python, "-m", "cyborg.cli.main", "ros", "node", module,
                "--master", self.uri, *node_args]  # fmt: skip

    def clock_argv(self, speed: float, start: float) -> list[str]:
        return [self.python, "-m", "cyborg.cli.main", "ros", "clock",
                "--speed", str(speed), "--start", str(start)]  # fmt: skip

    def clock_running(self) -> bool:
        publishers = dict(self._master().getSystemState()[0])
        return "/cyborg_clock" in publishers.get(CLOCK, [])

    def ready_argv(self, node_names: Sequence[str], node_args: Sequence[str], since: float) -> None:
        return None  # `ros up` says when its nodes are registered; no probe

    def open_process(self, node_name: str, *, sim_time: bool | None, seed: int) -> NodeProcess:
        from cyborg.middleware.ros1.node import RosProcess, RosUnavailable

        try:
            return RosProcess(node_name, master_uri=self.uri, sim_time=sim_time, seed=seed)
        except RosUnavailable as exc:
            raise CyborgError(str(exc)) from exc

    def graph(self, process: NodeProcess) -> tuple[set[str], dict[str, int]]:
        publishers, subscribers, _ = self._master(process.node.name).getSystemState()
        nodes = {n for _, names in publishers + subscribers for n in names}
        return nodes, {topic: len(names) for topic, names in subscribers}

    def publisher_ready(self, publisher: Publisher[Any], subscribers: int) -> bool:
        return publisher.subscriber_count() >= max(1, subscribers)


def process_opener(master_uri: str | None = None, sim_time: bool | None = None) -> Any:
    """For `run_module`: (node name, seed) -> this process as that ROS 1 node."""

    def open_process(node_name: str, seed: int) -> NodeProcess:
        from cyborg.middleware.ros1.node import RosProcess, RosUnavailable

        try:
            return RosProcess(node_name, master_uri=master_uri, sim_time=sim_time, seed=seed)
        except RosUnavailable as exc:
            raise CyborgError(str(exc)) from exc

    return open_process
