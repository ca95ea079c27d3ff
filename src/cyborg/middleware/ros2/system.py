"""ROS 2 for the process launcher and the process scenarios (`cyborg ros2 up|node`,
`cyborg scenario X --ros2`).

No master: nodes find each other by DDS discovery in their `ROS_DOMAIN_ID`.
Every process runs with the ROS 2 venv's interpreter (`cyborg.middleware.ros2.env.python()`,
made by `cyborg ros2 setup`), so the launcher itself may run in the main venv.
ROS 2 has no global `use_sim_time`: each node gets `--sim-time`. The clock
process writes a ready file once `/clock` runs, which is how a launcher without
rclpy knows it may start the modules. The node API itself is
`cyborg.middleware.ros2`.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.launch.processes import NodeProcess
from cyborg.node.api import Publisher


def ros2_python() -> str:
    """The interpreter of a ROS 2 process: this one if it has rclpy, else the ROS 2 venv's."""
    if importlib.util.find_spec("rclpy") is not None:
        return sys.executable
    explicit = os.environ.get("CYBORG_ROS2_PYTHON")
    if explicit:
        return explicit
    from cyborg.middleware.ros2 import env as ros2env

    return str(ros2env.python())


def rclpy_here() -> bool:
    return importlib.util.find_spec("rclpy") is not None


class Ros2Middleware:
    label = "ROS 2"
    composes = True

    def __init__(self, domain_id: int | None = None, python: str | None = None) -> None:
        self.domain_id = domain_id
        self.python = python or ros2_python()
        self.sim_time = False
        self._dir: Path | None = None

    @property
    def address(self) -> str:
        domain = self.domain_id if self.domain_id is not None else os.environ.get("ROS_DOMAIN_ID")
        return f"ROS 2 domain {domain or 0}"

    @property
    def run_info(self) -> dict[str, Any]:
        domain = self.domain_id if self.domain_id is not None else os.environ.get("ROS_DOMAIN_ID")
        return {"middleware": "ros2", "domain_id": int(domain or 0)}

    def check(self) -> None:
        if self.python == sys.executable and rclpy_here():
            return
        if not Path(self.python).is_file():
            raise CyborgError(
                f"no ROS 2 environment at {self.python}: run `cyborg ros2 setup` first"
            )
        from cyborg.middleware.ros2 import env as ros2env

        probe = subprocess.run(
            [self.python, "-c", "import rclpy, rclpy.action, cyborg"],
            capture_output=True,
            text=True,
            timeout=60,
            check=False,
            env=ros2env.process_env(),
        )
        if probe.returncode != 0:
            last = (probe.stderr.strip().splitlines() or ["?"])[-1]
            raise CyborgError(f"the ROS 2 environment is not usable ({last}): `cyborg ros2 setup`")

    def prepare(self, env: dict[str, str]) -> None:
        from cyborg.middleware.ros2 import env as ros2env

        # without PYTHONPATH (another tree, ROS 1's, would shadow ROS 2); on a sourced
        # install its paths with cyborg's interface overlay first
        prepared = ros2env.process_env(env)
        env.clear()
        env.update(prepared)
        if self.domain_id is not None:
            env["ROS_DOMAIN_ID"] = str(self.domain_id)
        self._dir = Path(tempfile.mkdtemp(prefix="cyborg-ros2-launch-"))

    def start_infrastructure(self, env: dict[str, str]) -> None:
        return None  # DDS discovery: nothing to start

    def stop_infrastructure(self) -> None:
        if self._dir is not None:
            shutil.rmtree(self._dir, ignore_errors=True)
            self._dir = None

    def set_sim_time(self, on: bool, env: dict[str, str]) -> None:
        self.sim_time = on

    def module_argv(self, module: str, node_args: Sequence[str]) -> list[str]:
        """`module` may be a group, `a,b,c`: one process with a node per module."""
        flags = ["--sim-time"] if self.sim_time else []
        return [self.python, "-m", "cyborg.cli.main", "ros2", "node", module, *flags, *node_args]

    @property
    def _ready_file(self) -> Path:
        if self._dir is None:
            self._dir = Path(tempfile.mkdtemp(prefix="cyborg-ros2-launch-"))
        return self._dir / "clock.ready"

    def clock_argv(self, speed: float, start: float) -> list[str]:
        return [self.python, "-m", "cyborg.cli.main", "ros2", "clock",
                "--speed", str(speed), "--start", str(start),
                "--ready-file", str(self._ready_file)]  # fmt: skip

    def clock_running(self) -> bool:
        return self._ready_file.is_file()

    def ready_argv(
        self, node_names: Sequence[str], node_args: Sequence[str], since: float
    ) -> list[str]:
        return [self.python, "-m", "cyborg.cli.main", "ros2", "ready",
                "--nodes", ",".join(node_names), "--since", repr(since), *node_args]  # fmt: skip

    def open_process(self, node_name: str, *, sim_time: bool | None, seed: int) -> NodeProcess:
        return process_opener(sim_time, self.domain_id)(node_name, seed)

    def graph(self, process: NodeProcess) -> tuple[set[str], dict[str, int]]:
        rcl = process.node.rcl  # type: ignore[attr-defined]
        nodes = {
            f"{namespace.rstrip('/')}/{name}"
            for name, namespace in rcl.get_node_names_and_namespaces()
        }
        counts = {
            topic: rcl.count_subscribers(topic) for topic, _ in rcl.get_topic_names_and_types()
        }
        return nodes, counts

    def publisher_ready(self, publisher: Publisher[Any], subscribers: int) -> bool:
        return publisher.subscriber_count() >= max(1, subscribers)


def process_opener(sim_time: bool | None = None, domain_id: int | None = None) -> Any:
    """For `run_module`: (node name, seed) -> this process as that ROS 2 node."""

    def open_process(node_name: str, seed: int) -> NodeProcess:
        from cyborg.middleware.ros2.node import Ros2Process, Ros2Unavailable

        try:
            return Ros2Process(node_name, sim_time=sim_time, seed=seed, domain_id=domain_id)
        except Ros2Unavailable as exc:
            raise CyborgError(str(exc)) from exc

    return open_process


def run_clock(
    start: float, speed: float = 1.0, rate: float = 100.0, ready: Path | None = None
) -> None:
    """Publish `/clock` (rosgraph_msgs/Clock) as the node `cyborg_clock` until SIGTERM/SIGINT;
    `/cyborg_clock/set_time` and `/cyborg_clock/set_speed` (std_msgs/Float64) steer it."""
    import signal
    import threading
    import time

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    from cyborg.launch.sim_clock import SimulatedClock
    from cyborg.middleware.ros2.qos import topic_qos
    from cyborg.middleware.ros2.spin import spin_until_shutdown
    from cyborg.names import CLOCK, CLOCK_SET_SPEED, CLOCK_SET_TIME

    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = rclpy.create_node("cyborg_clock")
    stop = threading.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: stop.set())
    clock = SimulatedClock(start, speed)
    pub = node.create_publisher(Clock, CLOCK, topic_qos(CLOCK, publisher=True))
    node.create_subscription(Float64, CLOCK_SET_TIME, lambda m: clock.jump(float(m.data)), 10)
    node.create_subscription(Float64, CLOCK_SET_SPEED, lambda m: clock.set_speed(float(m.data)), 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(
        target=spin_until_shutdown, args=(executor, node.context), daemon=True
    )
    spinner.start()
    period = 1.0 / rate
    try:
        while not stop.is_set():
            now = clock.now()
            msg = Clock()
            msg.clock.sec = int(now // 1)
            msg.clock.nanosec = min(999_999_999, int((now - msg.clock.sec) * 1e9))
            pub.publish(msg)
            if ready is not None and not ready.exists():
                ready.write_text("running\n")
            time.sleep(period)
    finally:
        executor.shutdown(timeout_sec=1.0)
        spinner.join(timeout=2.0)  # a thread still in rclpy at exit aborts the process
        node.destroy_node()
        rclpy.try_shutdown()
