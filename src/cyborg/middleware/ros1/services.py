"""Services over rospy, with handlers run on the node's asyncio loop.

rospy serves each request on a thread of its own; the handler is run on the
loop (`run_coroutine_threadsafe`) and the thread waits for it with a bound.
Calls block in rospy, so they run on a daemon thread and are awaited on the
loop with the caller's timeout: a stuck server cannot hang the node or a test.
"""

from __future__ import annotations

import asyncio
import threading
from typing import TYPE_CHECKING, Any

from cyborg.middleware.loop_service import LoopServiceServer, check_request, read_answer
from cyborg.middleware.ros1.convert import from_ros, ros_service_class, to_ros
from cyborg.msgs.base import Message, ServiceSpec
from cyborg.node.api import ServiceError, ServiceUnavailable

if TYPE_CHECKING:
    from collections.abc import Callable

    from cyborg.middleware.ros1.node import RosNode

HANDLER_TIMEOUT = 30.0
"""Longest a service handler may take before rospy's thread gives up on it."""


class RosServiceServer(LoopServiceServer):
    def __init__(
        self,
        node: RosNode,
        name: str,
        srv_type: type[ServiceSpec],
        handler: Callable[[Any], Any],
    ) -> None:
        import rospy

        super().__init__(node, name, srv_type, handler)
        self._node: RosNode = node
        self._service = rospy.Service(name, ros_service_class(srv_type), self._on_request)

    def _on_request(self, ros_request: Any) -> Any:  # a rospy thread
        import rospy

        try:
            request = from_ros(ros_request, self.srv_type.Request)
            future = asyncio.run_coroutine_threadsafe(self._answer(request), self._node.loop)
            response = future.result(timeout=HANDLER_TIMEOUT)
        except Exception as exc:
            self._node.log.error("service %s failed: %r", self.name, exc)
            raise rospy.ServiceException(f"{self.name} failed: {exc}") from exc
        return to_ros(response)

    def close(self) -> None:
        self._service.shutdown("closed")


async def call_service(
    node: RosNode, name: str, srv_type: type[ServiceSpec], request: Message, timeout: float
) -> Any:
    """Call `name` and convert the answer; ServiceUnavailable / ServiceError on failure."""
    import rospy

    check_request(name, srv_type, request)
    loop = node.loop
    future: asyncio.Future[Any] = loop.create_future()

    def settle(ok: bool, value: Any) -> None:
        if not future.done():
            if ok:
                future.set_result(value)
            else:
                future.set_exception(value)

    def blocking() -> None:
        try:
            _wait_registered(name, timeout)
        except rospy.ROSException:
            outcome: tuple[bool, Any] = (
                False,
                ServiceUnavailable(f"service {name} is not available"),
            )
        except Exception as exc:  # the master unreachable, ...
            outcome = (False, ServiceUnavailable(f"service {name}: {exc}"))
        else:
            try:
                proxy = rospy.ServiceProxy(name, ros_service_class(srv_type))
                outcome = (True, proxy.call(to_ros(request)))
            except Exception as exc:
                outcome = (False, ServiceError(f"service {name} failed: {exc}"))
        try:
            loop.call_soon_threadsafe(settle, *outcome)
        except RuntimeError:
            pass  # the loop is gone: nobody waits any more

    threading.Thread(target=blocking, name=f"call {name}", daemon=True).start()
    try:
        answer = await asyncio.wait_for(future, timeout + 1.0)
    except TimeoutError as exc:
        raise ServiceError(f"service {name} timed out") from exc
    return read_answer(name, srv_type, answer, from_ros)


def _wait_registered(name: str, timeout: float) -> None:
    """Wait until the master knows a server for `name` (ROSException on timeout).

    Unlike `rospy.wait_for_service` it does not probe the server with a TCP
    connection, which makes rospy log "Inbound TCP/IP connection failed" there on
    every call.
    """
    import time

    import rosgraph
    import rospy

    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + max(0.0, timeout)
    while True:
        try:
            master.lookupService(name)
            return
        except rosgraph.MasterError:
            pass  # not registered (yet)
        if time.monotonic() >= deadline:
            raise rospy.ROSException(f"timeout exceeded while waiting for service {name}")
        time.sleep(0.02)
