"""`ros up`'s terminal without rospy's 'Inbound TCP/IP connection failed' at every start.

Its cause, reproduced: a connection to a node's TCPROS port that closes before it
sends its header (what rospy's own subscriber does with a duplicate connection when
two publisher updates race at start). The real node, a real master, a real socket.
"""

from __future__ import annotations

import socket
import subprocess
import sys
import time
import xmlrpc.client
from pathlib import Path

import pytest

from tests.ros.conftest import free_port, ros_env, stop_group

pytestmark = pytest.mark.ros


def test_a_connection_closed_before_its_header_leaves_the_terminal_quiet(tmp_path: Path) -> None:
    import rosgraph

    uri = f"http://localhost:{free_port()}"
    env = ros_env(uri, tmp_path)
    procs: list[subprocess.Popen[bytes]] = []
    try:
        procs.append(
            subprocess.Popen(
                ["rosmaster", "--core", "-p", uri.rsplit(":", 1)[1]],
                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
        )  # fmt: skip
        deadline = time.monotonic() + 10
        while not rosgraph.is_master_online(uri):
            assert time.monotonic() < deadline, "rosmaster did not start"
            time.sleep(0.1)
        node = subprocess.Popen(
            [sys.executable, "-m", "cyborg.cli.main", "ros", "node", "idle"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
        procs.append(node)
        master = rosgraph.Master("/probe", master_uri=uri)
        deadline = time.monotonic() + 30
        while True:
            assert node.poll() is None, node.stdout.read() if node.stdout else ""
            assert time.monotonic() < deadline, "the idle node never registered"
            try:
                node_uri = master.lookupNode("/cyborg_idle")
                break
            except Exception:
                time.sleep(0.2)
        topic = "/cyborg_idle/idle/status"
        deadline = time.monotonic() + 10
        while True:
            code, _, proto = xmlrpc.client.ServerProxy(node_uri).requestTopic(
                "/probe", topic, [["TCPROS"]]
            )
            if code == 1:
                break
            assert time.monotonic() < deadline, f"no publisher of {topic}"
            time.sleep(0.2)
        _, host, port = proto
        for _ in range(3):  # connect, send nothing, close: rospy's duplicate connection
            socket.create_connection((host, port), timeout=5).close()
        time.sleep(2.0)  # rospy's server thread logs the failure at once
        stop_group(node)  # type: ignore[arg-type]
        out = node.stdout.read().decode() if node.stdout else ""
        log = (tmp_path / "ros_log" / "cyborg_idle.log").read_text()
    finally:
        for proc in reversed(procs):
            stop_group(proc)  # type: ignore[arg-type]
    assert "Inbound TCP/IP connection failed" in log  # it happened, and the file keeps it
    assert "Inbound TCP/IP connection failed" not in out, out
