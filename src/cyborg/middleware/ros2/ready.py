"""When a ROS 2 system is ready: every action server of its states reachable (`ros2 up`).

A node shows in the graph before its module has made its servers (navigation
loads its map first), and a client reaches a server only once discovery has
matched all of its topics and services. So `cyborg ros2 up` starts this probe, a
short-lived ROS 2 node, beside the system: it holds an action client for every
state whose server one of the started nodes serves, and prints one line (how long
since the launcher began) once every one of them is reachable, then exits. The
launcher itself has no rclpy; this is how it knows, and the figure
`ros2.up_ready_s` is read from that line.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Iterable
from typing import Any

from cyborg.launch.config import SystemConfig

READY_LINE = "cyborg: ready in"
"""How the probe's line begins (the benchmark and tests look for it)."""


def state_servers(config: SystemConfig, node_names: Iterable[str]) -> list[str]:
    """The action servers (absolute names) of the behaviour's states served by a node of
    `node_names` (bare names, as in the catalog)."""
    nodes = {"/" + name.strip("/") for name in node_names}
    states = config.load_behaviour().states.values()
    actions = {"/" + s.action.strip("/") for s in states if s.action}
    return sorted(a for a in actions if "/" + a.strip("/").split("/")[0] in nodes)


def wait_ready(
    config: SystemConfig, node_names: Iterable[str], since: float, timeout: float
) -> int:
    """Block until every state server of `node_names` is reachable; print the ready line
    (seconds since `since`, a `time.monotonic()` of the launcher) and return 0, or say
    which are missing after `timeout` seconds and return 1."""
    from cyborg.middleware.ros2.system import process_opener
    from cyborg.msgs.cyborg_controller import StateMachineAction

    process = process_opener()("cyborg_ready_probe", 0)
    try:
        servers = state_servers(config, node_names)
        clients: dict[str, Any] = {
            name: process.node.action_client(name, StateMachineAction) for name in servers
        }
        deadline = time.monotonic() + timeout
        while True:
            process.run(asyncio.sleep(0.05))
            missing = [name for name, c in clients.items() if not c.server_available]
            if not missing:
                took = time.monotonic() - since
                print(f"{READY_LINE} {took:.1f} s: {len(servers)} action servers reachable")
                return 0
            if time.monotonic() > deadline:
                print(f"cyborg: not ready within {timeout:g} s: {', '.join(missing)} not reachable")
                return 1
    finally:
        process.shutdown()
