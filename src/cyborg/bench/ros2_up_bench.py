"""ROS 2 memory and start-up: `cyborg ros2 up` with one process per module and composed,
and a bare rclpy process as the floor.

Each runs in a private network namespace made for the run (`cyborg.bench.ros2_bench`).
`ros2 up` is started as a user starts it; its ready time is from starting the command to
its line "ready in", printed once every action server of the behaviour's states is
reachable (`cyborg.middleware.ros2.ready`). Memory is the resident memory summed over the
launcher and every process below it, `SETTLE_S` after ready (the probe has ended by
then). The bare process imports rclpy, makes one node and spins it: what any ROS 2
Python process costs here before it does anything. Without ROS 2 (or root) it yields
no figures and logs why.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark
from cyborg.bench.ros2_bench import _Namespace, _usable, bench_env
from cyborg.bench.ros_memory_bench import descendants, rss_mb
from cyborg.middleware.ros2.ready import READY_LINE

SETTLE_S = 3.0
"""Seconds a system gets after it is ready before it is measured."""
BARE = (
    "import rclpy, time\n"
    "from rclpy.executors import SingleThreadedExecutor\n"
    "rclpy.init()\n"
    "node = rclpy.create_node('cyborg_bare')\n"
    "executor = SingleThreadedExecutor()\n"
    "executor.add_node(node)\n"
    "print('up', flush=True)\n"
    "executor.spin()\n"
)


def bare_process(space: _Namespace, python: str) -> float:
    """The resident memory of a process that only runs one rclpy node."""
    proc = space.start([python, "-c", BARE], stdout=subprocess.PIPE)
    try:
        assert proc.stdout is not None
        if proc.stdout.readline().decode().strip() != "up":
            raise RuntimeError("the bare rclpy process did not start")
        time.sleep(SETTLE_S)
        return rss_mb(proc.pid)
    finally:
        space.stop_all()


def ros2_up(space: _Namespace, extra: list[str]) -> tuple[float, float, int, str]:
    """(ready seconds, total MB, processes, the ready line) of `cyborg ros2 up EXTRA`."""
    started = time.monotonic()
    proc = space.start(
        [sys.executable, "-m", "cyborg.cli.main", "ros2", "up", *extra], stdout=subprocess.PIPE
    )
    try:
        assert proc.stdout is not None
        while True:
            line = proc.stdout.readline().decode()
            if not line:
                raise RuntimeError(f"cyborg ros2 up {' '.join(extra)} ended before ready")
            if line.startswith("cyborg: not ready"):
                raise RuntimeError(line.strip())
            if line.startswith(READY_LINE):
                ready = time.monotonic() - started
                break
        time.sleep(SETTLE_S)
        pids = [pid for pid in descendants(proc.pid) if rss_mb(pid) > 0]
        return ready, sum(rss_mb(pid) for pid in pids), len(pids), line.strip()
    finally:
        space.stop_all()


@benchmark("ros2", middleware="ros2")
def up_memory_and_ready(quick: bool) -> list[Figure]:
    python = _usable()
    if python is None:
        return []
    with tempfile.TemporaryDirectory(prefix="cyborg-ros2-up-bench-") as tmp:
        home = Path(tmp)
        env = bench_env(home)
        load = os.getloadavg()[0]
        space = _Namespace(home, env)
        try:
            floor = bare_process(space, python)
            separate = ros2_up(space, [])
            composed = ros2_up(space, ["--compose"])
        finally:
            space.close()
    where = f"private netns, load average {load:.1f} at the start"
    figures = [
        Figure("ros2.bare_rclpy_process_rss_mb", round(floor, 1), "MB",
               f"one rclpy node spinning, nothing else, {SETTLE_S:g} s after it is up"),
    ]  # fmt: skip
    for prefix, (ready, total, count, _line) in (
        ("ros2.up", separate),
        ("ros2.composed_up", composed),
    ):
        form = "composed (--compose)" if "composed" in prefix else "one process per module"
        figures += [
            Figure(f"{prefix}_total_rss_mb", round(total, 1), "MB",
                   f"`cyborg ros2 up`, {form}: {count} processes (the launcher and below), "
                   f"{SETTLE_S:g} s after ready"),
            Figure(f"{prefix}_ready_s", round(ready, 2), "s",
                   f"{form}: from the command to every action server reachable, {where}"),
        ]  # fmt: skip
    return figures
