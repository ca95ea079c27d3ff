"""ROS 1 memory: what one module process and the whole `cyborg ros up` take.

A placeholder module (the joke) as its own node, `cyborg ros node joke`, on a
private `rosmaster`: its resident memory once it registered its action server and
settled. Then `cyborg ros up` (every module its own process): the sum over the
launcher and all the processes it started (the master excluded). Without ROS 1
installed it yields no figures (and logs why).
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark
from cyborg.bench.ros_bench import _free_port, _Processes
from cyborg.names import STATE_CHANGE

log = logging.getLogger("cyborg.bench.ros")
SETTLE_S = 3.0
"""Seconds a process gets after it is up before it is measured."""


def rss_mb(pid: int) -> float:
    """A process's resident memory (0 when it is gone)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return 0.0


def descendants(pid: int) -> list[int]:
    """`pid` and every process below it (from /proc's parent links)."""
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        parent = int(stat.rsplit(")", 1)[1].split()[1])
        children.setdefault(parent, []).append(int(entry.name))
    found, todo = [], [pid]
    while todo:
        current = todo.pop()
        found.append(current)
        todo.extend(children.get(current, []))
    return found


def _wait_for(predicate: object, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():  # type: ignore[operator]
        if time.monotonic() > deadline:
            raise RuntimeError(f"{what} within {timeout:g} s")
        time.sleep(0.1)


def _node_up(uri: str, topic: str) -> bool:
    import rosgraph

    publishers, _, _ = rosgraph.Master("/cyborg_bench", master_uri=uri).getSystemState()
    return any(name == topic for name, _ in publishers)


def module_process(uri: str, env: dict[str, str]) -> float:
    procs = _Processes(env)
    try:
        proc = procs.start(
            [sys.executable, "-m", "cyborg.cli.main", "ros", "node", "joke", "--master", uri]
        )
        _wait_for(lambda: _node_up(uri, "/cyborg_joke/joke/status"), 60.0, "the joke node not up")
        time.sleep(SETTLE_S)
        return rss_mb(proc.pid)
    finally:
        procs.stop()


def ros_up(uri: str, env: dict[str, str]) -> tuple[float, int]:
    procs = _Processes(env)
    try:
        proc = procs.start(
            [sys.executable, "-m", "cyborg.cli.main", "ros", "up", "--master", uri],
            stdout=subprocess.PIPE,
        )
        assert proc.stdout is not None
        line = proc.stdout.readline().decode()  # "cyborg: N nodes on URI; ..." once all started
        if "nodes on" not in line:
            raise RuntimeError(f"cyborg ros up did not start: {line.strip()!r}")
        _wait_for(lambda: _node_up(uri, STATE_CHANGE), 60.0, "no controller")
        time.sleep(SETTLE_S)
        pids = descendants(proc.pid)
        return sum(rss_mb(pid) for pid in pids), len(pids)
    finally:
        procs.stop()


@benchmark("ros", middleware="ros1")
def module_memory(quick: bool) -> list[Figure]:
    from cyborg.middleware.ros1.node import master_online, ros_installed

    if not ros_installed():
        log.warning("ROS 1 is not installed: no ros memory figures (see docs/ros.md)")
        return []
    port = _free_port()
    uri = f"http://localhost:{port}"
    with tempfile.TemporaryDirectory(prefix="cyborg-ros-memory-") as tmp:
        env = dict(os.environ, ROS_MASTER_URI=uri, CYBORG_HOME=tmp, ROS_HOME=tmp)
        master = _Processes(env)
        master.start(["rosmaster", "--core", "-p", str(port)])
        try:
            _wait_for(lambda: master_online(uri), 10.0, "rosmaster did not start")
            joke = module_process(uri, env)
            total, count = ros_up(uri, env)
        finally:
            master.stop()
    return [
        Figure(
            "ros.module_process_rss_mb",
            round(joke, 1),
            "MB",
            f"`cyborg ros node joke` (a placeholder module), {SETTLE_S:g} s after it is up",
        ),
        Figure(
            "ros.ros_up_total_rss_mb",
            round(total, 1),
            "MB",
            f"`cyborg ros up`: {count} processes (the launcher and its nodes, not the master)",
        ),
    ]
