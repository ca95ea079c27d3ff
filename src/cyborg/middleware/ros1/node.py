"""The node API on ROS 1: one process, one rospy node, one asyncio loop.

rospy allows one `init_node` per process, so `RosProcess` is created once per
process and owns the single `RosNode`. Everything rospy delivers on its threads
(messages, service requests, action traffic, `/clock`) is handed to the loop
with `call_soon_threadsafe`, so module code runs exactly as on the embedded
middleware. Parameters live on the ROS parameter server.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import sys
from collections.abc import Iterator
from typing import Any

from cyborg.errors import NotAvailableError
from cyborg.middleware.loop_process import LoopProcess
from cyborg.middleware.ros1.actions import RosActionClient, RosActionServer
from cyborg.middleware.ros1.clock import follow_clock
from cyborg.middleware.ros1.log_noise import quiet_closed_before_header
from cyborg.middleware.ros1.services import RosServiceServer, call_service
from cyborg.middleware.ros1.topics import RosPublisher, RosSubscription
from cyborg.middleware.sim_loop import SimTimeLoop
from cyborg.middleware.threaded_node import ThreadedNode
from cyborg.node.api import _MISSING

_PROCESS: Any = None
"""The process's RosProcess once rospy.init_node ran (there can be only one)."""


class RosUnavailable(NotAvailableError):
    """ROS is not installed here, or no master answers at the URI: a user's to fix, so
    the CLI prints it as one line."""


def ros_installed() -> bool:
    try:
        with _without_numpy():
            import actionlib_msgs.msg  # noqa: F401
            import rosgraph  # noqa: F401
            import rospy  # noqa: F401
    except ImportError:
        return False
    return True


@contextlib.contextmanager
def _without_numpy() -> Iterator[None]:
    """Import ROS's Python packages without numpy, unless this process has it already.

    genpy imports numpy only to accept numpy scalars in float fields, and goes on
    without it; our messages reach it with plain floats (`cyborg.msgs` coerces them).
    numpy is a fifth of a placeholder module's process; a module that
    uses numpy (the base, the motivator) imports it itself later, as usual."""
    if "numpy" in sys.modules:
        yield
        return
    sys.modules["numpy"] = None  # type: ignore[assignment]  # import numpy: ImportError
    try:
        yield
    finally:
        if "numpy" in sys.modules and sys.modules["numpy"] is None:
            del sys.modules["numpy"]


def master_online(uri: str | None = None) -> bool:
    import rosgraph

    return bool(rosgraph.is_master_online(uri))


class RosNode(ThreadedNode):
    """The one node of a ROS process."""

    publisher_class = RosPublisher
    subscription_class = RosSubscription
    service_server_class = RosServiceServer
    action_server_class = RosActionServer
    action_client_class = RosActionClient
    _call_service = staticmethod(call_service)

    def __init__(self, process: RosProcess, name: str, seed: int) -> None:
        super().__init__(process, name, "/" + name.strip("/").rpartition("/")[0], seed)
        self.process: RosProcess = process

    def get_param(self, name: str, default: Any = _MISSING) -> Any:
        import rospy

        resolved = self.resolve(name)
        try:
            return rospy.get_param(resolved)
        except KeyError:
            if default is _MISSING:
                raise KeyError(resolved) from None
            return default

    def set_param(self, name: str, value: Any) -> None:
        import rospy

        rospy.set_param(self.resolve(name), value)

    def delete_param(self, name: str) -> None:
        import rospy

        with contextlib.suppress(KeyError):
            rospy.delete_param(self.resolve(name))


class RosProcess(LoopProcess):
    """rospy's node for this process plus the asyncio loop its callbacks run on.

    `sim_time=None` follows the parameter server's `/use_sim_time`; True sets it
    (and follows `/clock`), False forces wall time.
    """

    def __init__(
        self,
        node_name: str,
        *,
        master_uri: str | None = None,
        sim_time: bool | None = None,
        seed: int = 0,
        master_timeout: float = 5.0,
        clock_timeout: float = 30.0,
    ) -> None:
        global _PROCESS
        if _PROCESS is not None:
            raise RuntimeError(
                f"this process is already the ROS node {_PROCESS.node_name}: rospy allows one "
                "node per process"
            )
        if not ros_installed():
            raise RosUnavailable(
                "ROS 1 is not installed (apt-get install python3-rospy python3-actionlib ...; "
                "see docs/ros.md)"
            )
        import rosgraph
        import rospy

        if master_uri:
            os.environ["ROS_MASTER_URI"] = master_uri
        uri = rosgraph.get_master_uri()
        if not _wait_master(uri, master_timeout):
            raise RosUnavailable(f"no ROS master answers at {uri}")
        if sim_time:
            rosgraph.Master("/cyborg_setup", master_uri=uri).setParam("/use_sim_time", True)
        rospy.init_node(node_name, disable_signals=True)
        quiet_closed_before_header()
        _PROCESS = self
        self.node_name = rospy.get_name()
        simulated = bool(rospy.get_param("/use_sim_time", False)) if sim_time is None else sim_time
        self.loop: asyncio.AbstractEventLoop
        self._clock_sub: Any = None
        if simulated:
            loop = SimTimeLoop()
            self.loop = loop
            self._clock_sub = follow_clock(loop)
            if not loop.ticking.wait(clock_timeout):
                # starting at time 0 and jumping to the first stamp later would make every
                # periodic timer race through the ticks in between: refuse instead
                rospy.signal_shutdown("no /clock")
                raise RosUnavailable(
                    f"use_sim_time is set but nothing published /clock within "
                    f"{clock_timeout:.0f} s (start `cyborg ros clock` or a simulator)"
                )
        else:
            self.loop = asyncio.new_event_loop()
        self.node: RosNode = RosNode(self, rospy.get_name(), seed)
        self._stopping = False

    def shutdown(self) -> None:
        """Close the node, let cancellations run, stop rospy and close the loop."""
        if self._stopping:
            return
        self._stopping = True
        import rospy

        self.node.shutdown()
        self._cancel_tasks(lambda pending: asyncio.wait(pending, timeout=1.0))
        if self._clock_sub is not None:
            self._clock_sub.unregister()
        rospy.signal_shutdown("cyborg node shut down")
        self._close_loop()
        # _PROCESS stays set: rospy refuses a second init_node in this process


def _wait_master(uri: str, timeout: float) -> bool:
    import time

    import rosgraph

    deadline = time.monotonic() + timeout
    while True:
        if rosgraph.is_master_online(uri):
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.05)
