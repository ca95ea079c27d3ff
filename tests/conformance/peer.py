"""The promises' second party, written once over the node API (`serve_peer`).

Embedded runs it as another node of the system (`NodePeer`); on ROS it is a process of
its own (`ProcessPeer`: `peer.py ros1|ros2 NAME`, printing READY once it serves), so that
what reaches it crosses a process boundary: who sent a message, a parameter set before
the peer joined, a server that dies without a word (SIGKILL; embedded: `Node.kill`).
Each promise names its own peer, so a dead one's traces in the graph (DDS keeps a killed
participant until its lease ends) are not the next one's.
"""

from __future__ import annotations

import asyncio
import json
import select
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineResult
from cyborg.msgs.std_msgs import String
from cyborg.node.api import Node

TOLD = "/conformance/peer/told"
"""A parameter a promise sets before it starts the peer; the peer says what it read."""
START_TIMEOUT = 30.0
"""Seconds a peer process gets to say READY (a ROS 2 interpreter imports for seconds)."""


def action_of(name: str) -> str:
    """The peer's action server: its goals run until canceled (or the peer dies)."""
    return f"/conformance/{name.strip('/')}/act"


def says_of(name: str) -> str:
    """The peer's latched topic: the JSON of what TOLD held when it started (null: unset)."""
    return f"/conformance/{name.strip('/')}/says"


def serve_peer(node: Node) -> None:
    """What the peer does, on any adapter."""

    async def execute(goal: Any) -> StateMachineResult:
        await asyncio.sleep(3600)
        return StateMachineResult("succeeded", "")

    node.action_server(action_of(node.name), StateMachineAction, execute)
    says = node.publisher(says_of(node.name), String, latch=True)
    says.publish(String(json.dumps(node.get_param(TOLD, None))))


class NodePeer:
    """The peer as another node of this process (embedded)."""

    def __init__(self, node: Any) -> None:
        self.node = node
        serve_peer(node)

    def kill(self) -> None:
        """Die as a crashed process would: no goodbye."""
        self.node.kill()


class ProcessPeer:
    """The peer as a process of its own, started with this interpreter."""

    def __init__(self, adapter: str, name: str, env: dict[str, str] | None = None) -> None:
        self._log = tempfile.TemporaryFile()  # noqa: SIM115 - closed by kill()
        self.proc = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve()), adapter, name],
            env=env,
            stdout=subprocess.PIPE,
            stderr=self._log,
            text=True,
        )
        assert self.proc.stdout is not None
        deadline = time.monotonic() + START_TIMEOUT
        while time.monotonic() < deadline and self.proc.poll() is None:
            ready, _, _ = select.select([self.proc.stdout], [], [], 0.1)
            if ready and self.proc.stdout.readline().strip() == "READY":
                return
        self.kill()
        raise AssertionError(f"the peer {name} did not start: {self.stderr()[-1500:]}")

    def stderr(self) -> str:
        self._log.seek(0)
        return self._log.read().decode(errors="replace")

    def kill(self) -> None:
        """SIGKILL: no goodbye on the wire."""
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait(timeout=10)
        if self.proc.stdout is not None:
            self.proc.stdout.close()


def main(adapter: str, name: str) -> None:
    """Run the peer as a ROS process of its own until it is killed."""
    process: Any
    if adapter == "ros1":
        from cyborg.middleware.ros1.node import RosProcess

        process = RosProcess(name, sim_time=False)
    elif adapter == "ros2":
        from cyborg.middleware.ros2.node import Ros2Process

        process = Ros2Process(name, sim_time=False)
    else:
        raise SystemExit(f"peer.py ros1|ros2 NAME, not {adapter!r}")
    serve_peer(process.node)
    print("READY", flush=True)
    process.run_forever()


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
