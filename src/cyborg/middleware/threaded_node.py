"""The part of the ROS 1 and ROS 2 nodes that does not depend on the middleware.

Both run one asyncio loop fed from the middleware's own threads: `call_threadsafe`
hands a callback to the loop (dropped once the node or the loop closed, a failure
logged), and the node API's factories build the adapter's publisher, subscription,
service and action classes, which each adapter names, and keep them to close at
shutdown. Nothing here imports rospy or rclpy.
"""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Callable
from typing import Any, ClassVar, TypeVar

from cyborg.middleware.node_base import MiddlewareNode
from cyborg.middleware.sim_loop import make_clock
from cyborg.middleware.wall_ticker import WallTicker
from cyborg.msgs.base import ActionSpec, Message, ServiceSpec
from cyborg.node.actions import ExecuteCallback
from cyborg.node.api import (
    ActionClient,
    ActionServer,
    MessageCallback,
    Publisher,
    ServiceServer,
    Subscription,
)

M = TypeVar("M", bound=Message)
T = TypeVar("T")


class ThreadedNode(MiddlewareNode):
    """A node whose middleware calls it on other threads than its asyncio loop.

    Subclasses name their transport classes; each is built as
    `cls(node, resolved_name, ...)` with the node API's arguments in order.
    """

    publisher_class: ClassVar[Callable[..., Publisher[Any]]]
    subscription_class: ClassVar[Callable[..., Subscription]]
    service_server_class: ClassVar[Callable[..., ServiceServer]]
    action_server_class: ClassVar[Callable[..., ActionServer]]
    action_client_class: ClassVar[Callable[..., ActionClient]]
    _call_service: ClassVar[Callable[..., Awaitable[Any]]]
    """`(node, resolved_name, srv_type, request, timeout)` -> the response."""

    def __init__(self, process: Any, name: str, namespace: str, seed: int) -> None:
        super().__init__()
        self.process = process
        self._identify(name, namespace, seed)
        self.clock = make_clock(process.loop)
        self._closables: list[Any] = []
        self.ticker = WallTicker(self.call_threadsafe)
        """Wall-time periodic callbacks (heartbeats, liveness checks), on this node's loop."""

    @property
    def loop(self) -> asyncio.AbstractEventLoop:
        loop: asyncio.AbstractEventLoop = self.process.loop
        return loop

    # -- threads ------------------------------------------------------------
    def call_threadsafe(self, callback: Callable[..., Any], *args: Any) -> None:
        """Run `callback(*args)` on the loop, from any thread; dropped once the loop closed."""
        try:
            self.loop.call_soon_threadsafe(self._guarded_call, callback, args)
        except RuntimeError:
            pass  # the loop is closed: the process is ending

    def _guarded_call(self, callback: Callable[..., Any], args: tuple[Any, ...]) -> None:
        if self._closed:
            return
        try:
            callback(*args)
        except Exception:
            self.log.exception("callback %s failed", getattr(callback, "__qualname__", callback))

    # -- node API ---------------------------------------------------------------
    def _keep(self, thing: T) -> T:
        self._closables.append(thing)
        return thing

    def publisher(self, topic: str, msg_type: type[M], *, latch: bool = False) -> Publisher[M]:
        return self._keep(self.publisher_class(self, self.resolve(topic), msg_type, latch))

    def subscribe(
        self,
        topic: str,
        msg_type: type[M],
        callback: MessageCallback[M],
        *,
        queue_size: int = 100,
        latched: bool = False,
    ) -> Subscription:
        return self._keep(
            self.subscription_class(
                self, self.resolve(topic), msg_type, callback, queue_size, latched
            )
        )

    def serve(
        self, name: str, srv_type: type[ServiceSpec], handler: Callable[[Any], Any]
    ) -> ServiceServer:
        return self._keep(self.service_server_class(self, self.resolve(name), srv_type, handler))

    async def call(
        self, name: str, srv_type: type[ServiceSpec], request: Message, timeout: float = 5.0
    ) -> Any:
        return await self._call_service(self, self.resolve(name), srv_type, request, timeout)

    def action_server(
        self,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        *,
        cancel_by_task: bool = True,
    ) -> ActionServer:
        server = self.action_server_class(
            self, self.resolve(name), action_type, execute, cancel_by_task
        )
        return self._keep(server)

    def action_client(self, name: str, action_type: type[ActionSpec]) -> ActionClient:
        return self._keep(self.action_client_class(self, self.resolve(name), action_type))

    def _close_transport(self) -> None:
        self.ticker.stop()
        for thing in reversed(self._closables):
            try:
                thing.close()
            except Exception as exc:  # the middleware may already be shutting down
                self.log.debug("close of %r failed: %r", thing, exc)
        self._closables.clear()
