"""Services over rclpy, with handlers run on the node's asyncio loop.

A request arrives on the executor's thread; the handler runs on the loop and
the rclpy callback, a coroutine in a reentrant group, awaits the answer without
holding the executor, which keeps serving meanwhile. A call is sent
from the loop and its rclpy future is bridged back to the loop, bounded by the
caller's timeout.
"""

from __future__ import annotations

import asyncio
from typing import TYPE_CHECKING, Any

from cyborg.middleware.loop_service import LoopServiceServer, check_request, read_answer
from cyborg.middleware.ros2.convert import from_ros2, service_class, to_ros2
from cyborg.msgs.base import Message, ServiceSpec
from cyborg.node.api import ServiceError, ServiceUnavailable

if TYPE_CHECKING:
    from collections.abc import Callable

    from cyborg.middleware.ros2.node import Ros2Node

HANDLER_TIMEOUT = 30.0
"""Longest a service handler may take before the request is answered as failed."""


class Ros2ServiceServer(LoopServiceServer):
    def __init__(
        self,
        node: Ros2Node,
        name: str,
        srv_type: type[ServiceSpec],
        handler: Callable[[Any], Any],
    ) -> None:
        super().__init__(node, name, srv_type, handler)
        self._node: Ros2Node = node
        self._service = node.rcl.create_service(
            service_class(srv_type), name, self._on_request, callback_group=node.spin.reentrant
        )

    async def _on_request(self, ros_request: Any, ros_response: Any) -> Any:  # the executor
        try:
            request = from_ros2(ros_request, self.srv_type.Request)
            response = await self._node.await_loop(
                asyncio.wait_for(self._answer(request), HANDLER_TIMEOUT)
            )
            return to_ros2(response)
        except Exception as exc:
            # ROS 2 services have no error reply: the caller gets the empty response
            self._node.log.error("service %s failed: %r", self.name, exc)
            return ros_response

    def close(self) -> None:
        self._node.rcl.destroy_service(self._service)


async def call_service(
    node: Ros2Node, name: str, srv_type: type[ServiceSpec], request: Message, timeout: float
) -> Any:
    """Call `name` and convert the answer; ServiceUnavailable / ServiceError on failure."""
    check_request(name, srv_type, request)
    client = node.service_client(name, srv_type)
    if not await node.wait_until(client.service_is_ready, timeout, poll=0.01):
        raise ServiceUnavailable(f"service {name} is not available")
    future = client.call_async(to_ros2(request))
    try:
        answer = await asyncio.wait_for(node.bridge(future), timeout + 1.0)
    except TimeoutError as exc:
        raise ServiceError(f"service {name} timed out") from exc
    except Exception as exc:
        raise ServiceError(f"service {name} failed: {exc}") from exc
    return read_answer(name, srv_type, answer, from_ros2)
