"""ROS benchmark: event -> next goal ACTIVE over real ROS on loopback, ours against stock.

Each system runs as separate processes on a private `rosmaster` (see
`cyborg.middleware.ros1.bench_nodes`): ours is the real controller node on the
ROS adapter with two adapter action servers; stock is a minimal
SimpleActionClient controller with two SimpleActionServers; "minimal" runs that
minimal controller's steps on our adapter (isolating the actionlib
implementation from the real controller's own work). The same plain rospy
driver times all three in the same run. Without ROS installed it yields no
figures (and logs why).
"""

from __future__ import annotations

import json
import logging
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark

log = logging.getLogger("cyborg.bench.ros")
NODES = "cyborg.middleware.ros1.bench_nodes"


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _percentile(values: list[float], q: float) -> float:
    if len(values) == 1:
        return values[0]
    return statistics.quantiles(values, n=100, method="inclusive")[int(q) - 1]


class _Processes:
    def __init__(self, env: dict[str, str]) -> None:
        self.env = env
        self.procs: list[subprocess.Popen[bytes]] = []

    def start(
        self, argv: list[str], stdout: int | None = subprocess.DEVNULL
    ) -> subprocess.Popen[bytes]:
        proc = subprocess.Popen(
            argv, env=self.env, stdout=stdout, stderr=subprocess.DEVNULL, start_new_session=True
        )
        self.procs.append(proc)
        return proc

    def stop(self) -> None:
        from cyborg.launch.processes import stop_group

        for proc in reversed(self.procs):
            stop_group(proc, grace=3.0)
        self.procs.clear()


def _run_variant(variant: str, count: int, uri: str, home: Path) -> tuple[list[float], int]:
    env = dict(os.environ, ROS_MASTER_URI=uri, CYBORG_HOME=str(home), ROS_HOME=str(home))
    procs = _Processes(env)
    python = sys.executable
    try:
        if variant == "stock":
            procs.start([python, "-m", NODES, "stock_servers"])
            procs.start([python, "-m", NODES, "stock_controller"])
        elif variant == "minimal":
            procs.start([python, "-m", NODES, "our_servers"])
            procs.start([python, "-m", NODES, "minimal_controller"])
        else:
            from cyborg.middleware.ros1.bench_nodes import BEHAVIOUR

            behaviour = home / "bench.yaml"
            behaviour.write_text(BEHAVIOUR)
            procs.start([python, "-m", NODES, "our_servers"])
            procs.start(
                [python, "-m", "cyborg.cli.main", "ros", "node", "controller",
                 "--master", uri, "--behaviour", str(behaviour)]
            )  # fmt: skip
        driver = procs.start([python, "-m", NODES, "driver", str(count)], stdout=subprocess.PIPE)
        out, _ = driver.communicate(timeout=60 + count * 2 * 2.0)
        report = json.loads(out.decode().strip().splitlines()[-1])
        if "error" in report:
            raise RuntimeError(report["error"])
        return list(report["latencies_ms"]), int(report["missed"])
    finally:
        procs.stop()


@benchmark("ros", middleware="ros1")
def event_to_active(quick: bool) -> list[Figure]:
    from cyborg.middleware.ros1.node import master_online, ros_installed

    if not ros_installed():
        log.warning("ROS 1 is not installed: no ros figures (see docs/ros.md)")
        return []
    count = 40 if quick else 400
    port = _free_port()
    uri = f"http://localhost:{port}"
    with tempfile.TemporaryDirectory(prefix="cyborg-ros-bench-") as tmp:
        home = Path(tmp)
        master = _Processes(dict(os.environ, ROS_HOME=tmp))
        master.start(["rosmaster", "--core", "-p", str(port)])
        try:
            deadline = time.monotonic() + 10.0
            while not master_online(uri):
                if time.monotonic() > deadline:
                    raise RuntimeError("rosmaster did not start")
                time.sleep(0.05)
            runs = {v: _run_variant(v, count, uri, home) for v in ("ours", "stock", "minimal")}
        finally:
            master.stop()
    note = f"{count} switches on loopback, separate processes"
    figures = []
    for prefix, (values, missed) in (
        ("ros.event_to_active", runs["ours"]),
        ("ros.stock_actionlib_event_to_active", runs["stock"]),
        ("ros.adapter_minimal_controller_event_to_active", runs["minimal"]),
    ):
        if values:
            figures += [
                Figure(f"{prefix}_p50_ms", round(statistics.median(values), 3), "ms", note),
                Figure(f"{prefix}_p99_ms", round(_percentile(values, 99), 3), "ms", note),
                Figure(f"{prefix}_max_ms", round(max(values), 3), "ms", note),
            ]
        figures.append(Figure(f"{prefix}_missed", float(missed), "count", "no ACTIVE within 2 s"))
    return figures
