"""The embedded middleware: topics, services, parameters and actions in one process.

Semantics follow ROS 1 where a module could tell the difference: delivery is
asynchronous (a publish never runs a subscriber inline; deliveries run in the order
they were published, in batches where nothing else came between), each subscription has
a bounded queue that drops its oldest message, latched topics replay their last
message, parameters are copied in and out, and action goals go through the
actionlib states of `cyborg.node.actions`. When a node dies its action clients'
goals become LOST at once, the embedded counterpart of actionlib's status
time-out.
"""

from __future__ import annotations

import asyncio
import copy
import datetime as _dt
import inspect
from collections.abc import Awaitable, Callable, Coroutine
from typing import Any, TypeVar

from cyborg.middleware.embedded.deliveries import Deliveries
from cyborg.middleware.embedded.virtual_loop import VirtualTimeLoop
from cyborg.middleware.goal_client import GoalClient
from cyborg.middleware.loop_queue import DropOldest
from cyborg.middleware.loop_service import check_request
from cyborg.middleware.node_base import MiddlewareNode
from cyborg.middleware.publish_check import check_publish
from cyborg.msgs.base import ActionSpec, Message, MessageError, ServiceSpec
from cyborg.node.actions import (
    ActionServerCore,
    ClientGoal,
    ExecuteCallback,
    ServerGoal,
)
from cyborg.node.api import (
    _MISSING,
    ActionClient,
    ActionServer,
    MessageCallback,
    MessageInfo,
    Publisher,
    ServiceError,
    ServiceServer,
    ServiceUnavailable,
    Subscription,
)
from cyborg.node.clock import DEFAULT_SIM_START, Clock, SimClock, WallClock
from cyborg.node.names import resolve

M = TypeVar("M", bound=Message)
T = TypeVar("T")


class _Topic:
    def __init__(self, name: str, msg_type: type[Message]) -> None:
        self.name = name
        self.msg_type = msg_type
        self.subscriptions: list[_EmbeddedSubscription] = []
        self.publishers = 0
        self.latched: tuple[Message, MessageInfo] | None = None


class _EmbeddedPublisher(Publisher[M]):
    def __init__(self, node: EmbeddedNode, topic: _Topic, latch: bool) -> None:
        self._node = node
        self._topic = topic
        self.topic = topic.name
        self.msg_type = topic.msg_type  # type: ignore[assignment]
        self._latch = latch
        self._closed = False
        topic.publishers += 1

    def publish(self, msg: M) -> None:
        check_publish(self.topic, self._topic.msg_type, msg, self._closed or self._node.closed)
        info = MessageInfo(self._node.name, self.topic, self._node.clock.now())
        if self._latch:
            self._topic.latched = (msg, info)
        for sub in list(self._topic.subscriptions):
            sub.enqueue(msg, info)

    def subscriber_count(self) -> int:
        return len(self._topic.subscriptions)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._topic.publishers -= 1


class _EmbeddedSubscription(Subscription):
    def __init__(
        self,
        node: EmbeddedNode,
        topic: _Topic,
        callback: MessageCallback[Any],
        queue_size: int,
    ) -> None:
        self._node = node
        self._topic = topic
        self.topic = topic.name
        self._callback = callback
        self._bounded: DropOldest[tuple[Message, MessageInfo]] = DropOldest(
            topic.name, queue_size, node.log
        )
        self._queue = self._bounded.items
        self._closed = False

    @property
    def dropped(self) -> int:
        return self._bounded.dropped

    def enqueue(self, msg: Message, info: MessageInfo) -> None:
        self._bounded.append((msg, info))
        self._node.system.deliveries.push(self)

    def deliver_one(self) -> None:
        """The oldest queued message to the callback (none: dropped, or closed)."""
        if self._closed or not self._queue:
            return
        msg, info = self._queue.popleft()
        self._node.run_callback(self._callback, msg, info)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._queue.clear()
            if self in self._topic.subscriptions:
                self._topic.subscriptions.remove(self)


class _EmbeddedService(ServiceServer):
    def __init__(
        self,
        node: EmbeddedNode,
        name: str,
        srv_type: type[ServiceSpec],
        handler: Callable[..., Any],
    ) -> None:
        self._node = node
        self.name = name
        self.srv_type = srv_type
        self.handler = handler

    def close(self) -> None:
        system = self._node.system
        if system.services.get(self.name) is self:
            del system.services[self.name]


class _EmbeddedServerTransport:
    """Delivers a server's status, feedback and result to the goal's client."""

    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self._loop = loop
        self.alive = True

    def send_status(self, goal: ServerGoal[Any, Any, Any]) -> None:
        if not self.alive:
            return
        client_goal: ClientGoal[Any, Any, Any] = goal.reply_to
        self._loop.call_soon(client_goal.update_status, goal.status, goal.status_text)

    def send_feedback(self, goal: ServerGoal[Any, Any, Any], feedback: Message) -> None:
        if not self.alive:
            return
        client_goal: ClientGoal[Any, Any, Any] = goal.reply_to
        self._loop.call_soon(client_goal.update_feedback, feedback)

    def send_result(self, goal: ServerGoal[Any, Any, Any], result: Message) -> None:
        if not self.alive:
            return
        client_goal: ClientGoal[Any, Any, Any] = goal.reply_to
        self._loop.call_soon(client_goal.update_result, goal.status, result, goal.status_text)


class _EmbeddedActionServer(ActionServer):
    def __init__(
        self,
        node: EmbeddedNode,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        cancel_by_task: bool,
    ) -> None:
        self._node = node
        self.name = name
        self.action_type = action_type
        self.transport = _EmbeddedServerTransport(node.loop)
        self.core = ActionServerCore(
            name,
            action_type,
            execute,
            self.transport,
            lambda coro, task_name: node.spawn(coro, task_name),
            node.log,
            cancel_by_task=cancel_by_task,
        )

    @property
    def active_goal(self) -> ServerGoal[Any, Any, Any] | None:
        return self.core.active

    def close(self) -> None:
        self._node.system._remove_action_server(self, abrupt=False)


class _EmbeddedActionClient(GoalClient):
    _node: EmbeddedNode

    def __init__(self, node: EmbeddedNode, name: str, action_type: type[ActionSpec]) -> None:
        self._node = node
        self.name = name
        self.action_type = action_type
        self.goals: dict[str, ClientGoal[Any, Any, Any]] = {}
        self._closed = False

    @property
    def _server(self) -> _EmbeddedActionServer | None:
        server = self._node.system.action_servers.get(self.name)
        if server is not None and server.action_type is not self.action_type:
            return None
        return server

    @property
    def server_available(self) -> bool:
        return self._server is not None

    async def wait_for_server(self, timeout: float) -> bool:
        system = self._node.system
        if self.server_available:
            return True
        waiter = system.loop.create_future()
        system.server_waiters.setdefault(self.name, []).append(waiter)
        try:
            await asyncio.wait_for(asyncio.shield(waiter), timeout)
        except TimeoutError:
            pass
        finally:
            waiters = system.server_waiters.get(self.name, [])
            if waiter in waiters:
                waiters.remove(waiter)
        return self.server_available

    def send_goal(
        self,
        goal: Message,
        on_feedback: Callable[[ClientGoal[Any, Any, Any], Message], None] | None = None,
        on_status: Callable[[ClientGoal[Any, Any, Any]], None] | None = None,
    ) -> ClientGoal[Any, Any, Any]:
        handle, reachable = self._open(
            goal, on_feedback, on_status, lambda: self._server is not None and not self._closed
        )
        server = self._server
        if not reachable or server is None:
            return handle
        node = self._node
        node.loop.call_soon(server.core.receive_goal, handle.goal_id, goal, node.name, handle)
        return handle

    def _send_cancel(self, handle: ClientGoal[Any, Any, Any]) -> None:
        server = self._server
        if server is not None:
            self._node.loop.call_soon(server.core.receive_cancel, handle.goal_id)

    def cancel_all(self) -> None:
        server = self._server
        if server is not None:
            self._node.loop.call_soon(server.core.receive_cancel_all)

    def close(self) -> None:
        self._closed = True
        self._node.system.action_clients.discard(self)


class EmbeddedNode(MiddlewareNode):
    """A node of the embedded middleware."""

    def __init__(self, system: EmbeddedSystem, name: str, namespace: str = "/") -> None:
        super().__init__()
        self.system = system
        self._identify(resolve(name, "/", namespace), namespace, system.seed)
        self.clock = system.clock
        self._publishers: list[Publisher[Any]] = []
        self._subscriptions: list[Subscription] = []
        self._services: list[ServiceServer] = []
        self._servers: list[_EmbeddedActionServer] = []
        self._clients: list[_EmbeddedActionClient] = []

    @property
    def loop(self) -> asyncio.AbstractEventLoop:
        return self.system.loop

    def publisher(self, topic: str, msg_type: type[M], *, latch: bool = False) -> Publisher[M]:
        pub: _EmbeddedPublisher[M] = _EmbeddedPublisher(
            self, self.system._topic(self.resolve(topic), msg_type), latch
        )
        self._publishers.append(pub)
        return pub

    def subscribe(
        self,
        topic: str,
        msg_type: type[M],
        callback: MessageCallback[M],
        *,
        queue_size: int = 100,
        latched: bool = False,
    ) -> Subscription:
        # every subscriber gets a latched channel's last message, as on ROS 1: `latched`
        # is what ROS 2 needs to be told
        channel = self.system._topic(self.resolve(topic), msg_type)
        sub = _EmbeddedSubscription(self, channel, callback, queue_size)
        channel.subscriptions.append(sub)
        self._subscriptions.append(sub)
        if channel.latched is not None:
            sub.enqueue(*channel.latched)
        return sub

    def serve(
        self, name: str, srv_type: type[ServiceSpec], handler: Callable[[Any], Any]
    ) -> ServiceServer:
        resolved = self.resolve(name)
        service = _EmbeddedService(self, resolved, srv_type, handler)
        self.system.services[resolved] = service
        self._services.append(service)
        self.system._wake_waiters(resolved)
        return service

    async def call(
        self, name: str, srv_type: type[ServiceSpec], request: Message, timeout: float = 5.0
    ) -> Any:
        resolved = self.resolve(name)
        check_request(resolved, srv_type, request)
        system = self.system
        deadline = self.loop.time() + timeout
        while resolved not in system.services:
            remaining = deadline - self.loop.time()
            if remaining <= 0:
                raise ServiceUnavailable(f"service {resolved} is not available")
            waiter = self.loop.create_future()
            system.server_waiters.setdefault(resolved, []).append(waiter)
            try:
                await asyncio.wait_for(asyncio.shield(waiter), remaining)
            except TimeoutError:
                pass
        service = system.services[resolved]
        if service.srv_type._type != srv_type._type:
            raise ServiceError(f"{resolved} is a {service.srv_type._type}, not {srv_type._type}")
        await asyncio.sleep(0)  # a call is never answered inline
        try:
            out = service.handler(request)
            if inspect.isawaitable(out):
                out = await asyncio.wait_for(out, max(0.0, deadline - self.loop.time()))
        except TimeoutError as exc:
            raise ServiceError(f"service {resolved} timed out") from exc
        except Exception as exc:
            service._node.log.error("service %s failed: %r", resolved, exc, exc_info=exc)
            raise ServiceError(f"service {resolved} failed: {exc}") from exc
        if not isinstance(out, srv_type.Response):
            raise ServiceError(f"service {resolved} returned {type(out).__name__}")
        return out

    def action_server(
        self,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        *,
        cancel_by_task: bool = True,
    ) -> ActionServer:
        resolved = self.resolve(name)
        if resolved in self.system.action_servers:
            raise ValueError(f"action server {resolved} already exists")
        server = _EmbeddedActionServer(self, resolved, action_type, execute, cancel_by_task)
        self.system.action_servers[resolved] = server
        self._servers.append(server)
        self.system._wake_waiters(resolved)
        return server

    def action_client(self, name: str, action_type: type[ActionSpec]) -> ActionClient:
        client = _EmbeddedActionClient(self, self.resolve(name), action_type)
        self.system.action_clients.add(client)
        self._clients.append(client)
        return client

    def get_param(self, name: str, default: Any = _MISSING) -> Any:
        resolved = self.resolve(name)
        if resolved in self.system.params:
            return copy.deepcopy(self.system.params[resolved])
        if default is _MISSING:
            raise KeyError(resolved)
        return default

    def set_param(self, name: str, value: Any) -> None:
        self.system.params[self.resolve(name)] = copy.deepcopy(value)

    def delete_param(self, name: str) -> None:
        self.system.params.pop(self.resolve(name), None)

    def _close_transport(self, abrupt: bool = False) -> None:
        for pub in self._publishers:
            pub.close()
        for sub in self._subscriptions:
            sub.close()
        for service in self._services:
            service.close()
        for server in self._servers:
            self.system._remove_action_server(server, abrupt=abrupt)
        for client in self._clients:
            client.close()
        self.system.nodes.pop(self.name, None)

    def kill(self) -> None:
        """Die as a crashed process would: no goodbye, clients find their goals LOST."""
        if self._closed:
            return
        self._closed = True
        self._close_transport(abrupt=True)
        for task in list(self._tasks):
            task.cancel()


class EmbeddedSystem:
    """One process holding every node; owns the event loop, the clock and the registries.

    `simulated=True` runs on virtual time (`speed=None`: as fast as the CPU allows;
    a number: that many simulated seconds per wall second); `simulated=False` runs
    on wall time. `seed` seeds every node's `random`.
    """

    def __init__(
        self,
        *,
        simulated: bool = True,
        speed: float | None = None,
        seed: int = 0,
        start: _dt.datetime | None = None,
    ) -> None:
        self.seed = seed
        self.simulated = simulated
        self.loop: asyncio.AbstractEventLoop
        self.clock: Clock
        if simulated:
            self.loop = VirtualTimeLoop(rate=speed)
            self.clock = SimClock(self.loop, (start or DEFAULT_SIM_START).timestamp())
        else:
            self.loop = asyncio.new_event_loop()
            self.clock = WallClock(self.loop, None if start is None else start.timestamp())
        self.deliveries = Deliveries(self.loop)
        """Every subscription's deliveries, in publish order, batched (deliveries.py)."""
        self.topics: dict[str, _Topic] = {}
        self.services: dict[str, _EmbeddedService] = {}
        self.action_servers: dict[str, _EmbeddedActionServer] = {}
        self.action_clients: set[_EmbeddedActionClient] = set()
        self.params: dict[str, Any] = {}
        self.nodes: dict[str, EmbeddedNode] = {}
        self.server_waiters: dict[str, list[asyncio.Future[None]]] = {}

    # -- nodes ---------------------------------------------------------------
    def node(self, name: str, namespace: str = "/") -> EmbeddedNode:
        node = EmbeddedNode(self, name, namespace)
        if node.name in self.nodes:
            # ROS 1 semantics: a new node of the same name replaces the old one
            self.nodes[node.name].log.warning("replaced by a new node of the same name")
            self.nodes[node.name].shutdown()
        self.nodes[node.name] = node
        return node

    def set_speed(self, speed: float | None) -> None:
        if isinstance(self.loop, VirtualTimeLoop):
            self.loop.rate = speed

    # -- running -------------------------------------------------------------
    def run(self, coro: Coroutine[Any, Any, T]) -> T:
        return self.loop.run_until_complete(coro)

    def run_for(self, seconds: float) -> None:
        """Run every node for `seconds` of clock time."""
        self.loop.run_until_complete(asyncio.sleep(seconds))

    def run_until(self, predicate: Callable[[], bool], timeout: float, poll: float = 0.01) -> bool:
        async def waiter() -> bool:
            deadline = self.loop.time() + timeout
            while not predicate():
                if self.loop.time() >= deadline:
                    return False
                await asyncio.sleep(poll)
            return True

        return self.loop.run_until_complete(waiter())

    def shutdown(self) -> None:
        for node in list(self.nodes.values()):
            node.shutdown()
        # let cancellations run, then close the loop
        for _ in range(2):  # tasks started while others were being cancelled get a second round
            pending = [t for t in asyncio.all_tasks(self.loop) if not t.done()]
            for task in pending:
                task.cancel()
            if pending:
                self.loop.run_until_complete(asyncio.wait(pending, timeout=1.0))
        for task in asyncio.all_tasks(self.loop):
            if not task.done():  # it swallowed its cancellation: end it as a dying process would
                task.killed_at_shutdown = True  # type: ignore[attr-defined]
                task.get_coro().close()
                task.cancel()
        self.loop.run_until_complete(asyncio.sleep(0))
        self.loop.run_until_complete(self.loop.shutdown_asyncgens())
        self.loop.close()

    def __enter__(self) -> EmbeddedSystem:
        return self

    def __exit__(self, *exc: object) -> None:
        if not self.loop.is_closed():
            self.shutdown()

    # -- registries ----------------------------------------------------------
    def _topic(self, name: str, msg_type: type[Message]) -> _Topic:
        topic = self.topics.get(name)
        if topic is None:
            topic = self.topics[name] = _Topic(name, msg_type)
        elif topic.msg_type is not msg_type:
            raise MessageError(f"topic {name} carries {topic.msg_type._type}, not {msg_type._type}")
        return topic

    def _wake_waiters(self, name: str) -> None:
        for waiter in self.server_waiters.pop(name, []):
            if not waiter.done():
                waiter.set_result(None)

    def _remove_action_server(self, server: _EmbeddedActionServer, *, abrupt: bool) -> None:
        if self.action_servers.get(server.name) is not server:
            return
        del self.action_servers[server.name]
        active = server.core.active
        task = active.task if active is not None else None
        if abrupt:
            server.transport.alive = False
            server.core.closed = True
            if task is not None:
                task.cancel()
        else:
            # a server that closes says how its goal ended (ABORTED: shutting down), as
            # ROS 1's and ROS 2's do; what it leaves open is lost once its task is done
            server.core.close()
            if task is not None and not task.done():
                task.add_done_callback(
                    lambda _done: self.loop.call_soon(self._lose_goals_of, server.name)
                )
                return
        self._lose_goals_of(server.name)

    def _lose_goals_of(self, name: str) -> None:
        """Goals still open on a server that is gone can never finish: tell their clients."""
        for client in self.action_clients:
            if client.name != name:
                continue
            for goal_id, handle in list(client.goals.items()):
                if not handle.done:
                    self.loop.call_soon(handle.lost, f"action server {name} went away")
                client.goals.pop(goal_id, None)

    def topic_names(self) -> list[str]:
        return sorted(self.topics)

    def wait_callbacks(self) -> Awaitable[None]:
        """Let every queued callback run (a few loop turns)."""

        async def turns() -> None:
            for _ in range(5):
                await asyncio.sleep(0)

        return turns()
