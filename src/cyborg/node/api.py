"""The abstract node API: what a module may use, on every middleware.

Adapters (`cyborg.middleware.embedded`, `cyborg.middleware.ros1`,
`cyborg.middleware.ros2`) implement the abstract methods; the loop helpers (timers,
sleep, tasks) are shared because every adapter runs a node's callbacks on an asyncio
event loop.
"""

from __future__ import annotations

import asyncio
import contextlib
import datetime as _dt
import inspect
import logging
import random
from abc import ABC, abstractmethod
from collections.abc import Awaitable, Callable, Coroutine
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from cyborg.msgs.base import ActionSpec, Message, ServiceSpec
from cyborg.node.actions import ClientGoal, ExecuteCallback, ServerGoal
from cyborg.node.clock import Clock

M = TypeVar("M", bound=Message)
T = TypeVar("T")

_MISSING: Any = object()


class ServiceError(RuntimeError):
    """A service call failed: the handler raised or returned nothing usable."""


class ServiceUnavailable(ServiceError):
    """No server for the service appeared within the timeout."""


@dataclass(frozen=True, slots=True)
class MessageInfo:
    """What a subscriber learns besides the message: who published it, where and when."""

    sender: str
    """The publishing node's name, e.g. '/cyborg_navigation' (ROS: the `callerid`)."""
    topic: str
    stamp: float
    """Receive time on the node's clock (seconds)."""
    sent: float | None = None
    """When the sender published it, on the sender's wall clock (seconds since the epoch),
    where the middleware says so (ROS 2's source timestamp); None where delivery keeps
    the order of sending anyway (embedded) or carries no time (ROS 1)."""


MessageCallback = Callable[[M, MessageInfo], "Awaitable[None] | None"]


class Publisher(ABC, Generic[M]):
    """Messages of one type out on one topic; made by `Node.publisher`."""

    topic: str
    msg_type: type[M]

    @abstractmethod
    def publish(self, msg: M) -> None:
        """Send `msg` to every subscriber; raises MessageError on a wrong type."""

    @abstractmethod
    def subscriber_count(self) -> int:
        """Subscribers connected now. On ROS they connect a while after subscribing: poll this
        before a publish that must not be lost."""

    @abstractmethod
    def close(self) -> None:
        """Stop publishing; `publish` raises RuntimeError afterwards. Safe to call twice."""


class Subscription(ABC):
    """A live subscription made by `Node.subscribe`; close it to stop the callbacks."""

    topic: str

    @property
    @abstractmethod
    def dropped(self) -> int:
        """Messages dropped because the queue was full (a slow subscriber)."""

    @abstractmethod
    def close(self) -> None:
        """Stop delivery, queued messages included; safe to call twice."""


class ServiceServer(ABC):
    """A service being answered, made by `Node.serve`."""

    name: str

    @abstractmethod
    def close(self) -> None:
        """Stop answering; later calls to the service find no server."""


class ActionServer(ABC):
    """A simple action server: one goal at a time, a new goal preempts the active one."""

    name: str

    @property
    @abstractmethod
    def active_goal(self) -> ServerGoal[Any, Any, Any] | None:
        """The goal executing now, or None when the server is idle."""

    @abstractmethod
    def close(self) -> None:
        """Stop taking goals: a pending goal is recalled, the active one is stopped (ABORTED)."""


class ActionClient(ABC):
    """Sends goals to one action server, made by `Node.action_client`; the server may come later."""

    name: str

    @abstractmethod
    async def wait_for_server(self, timeout: float) -> bool:
        """True once the server is reachable; False after `timeout` seconds of node time."""

    @property
    @abstractmethod
    def server_available(self) -> bool:
        """Whether a server is reachable right now, without waiting (see `wait_for_server`)."""

    @abstractmethod
    def send_goal(
        self,
        goal: Message,
        on_feedback: Callable[[ClientGoal[Any, Any, Any], Message], None] | None = None,
        on_status: Callable[[ClientGoal[Any, Any, Any]], None] | None = None,
    ) -> ClientGoal[Any, Any, Any]:
        """Send a goal; the returned handle follows its status until a terminal one."""

    def cancel_all(self) -> None:
        """Cancel every goal on the server, whoever sent it (actionlib's empty GoalID)."""
        raise NotImplementedError

    @abstractmethod
    def close(self) -> None:
        """Release the client; goals still open are not cancelled by it (cancel them first)."""


class Timer:
    """A periodic callback on the node clock; callbacks never overlap.

    Driven by loop callbacks, not a task: a tick costs no task step and no sleep
    future, and no extra loop turn either: the loop's timer calls the
    callback itself, where a task sleeping between ticks woke one turn before it ran.
    The first tick runs on the loop's first turn. A tick whose callback returns an
    awaitable goes on in a task that awaits it."""

    def __init__(self, node: Node, period: float, callback: Callable[[], Any], first: float):
        self._node = node
        self._period = period
        self._callback = callback
        self._first = first
        self._start = 0.0
        self._count = 0
        self._handle: asyncio.Handle | None = None
        self._task: asyncio.Task[None] | None = None
        self._cancelled = False
        self._handle = node.loop.call_soon(self._begin)

    def cancel(self) -> None:
        """Stop the timer, cancelling a tick still awaiting its callback; safe to call twice."""
        self._cancelled = True
        if self._handle is not None:
            self._handle.cancel()
        if self._task is not None:
            self._task.cancel()

    @property
    def active(self) -> bool:
        """False once cancelled or the node is closed: no more ticks will run."""
        return not self._cancelled and not self._node.closed

    def _begin(self) -> None:
        self._start = self._node.loop.time() + self._first
        self._sleep()

    def _sleep(self) -> None:
        if self._cancelled or self._node.closed:
            return
        loop = self._node.loop
        when = self._start + self._count * self._period  # on the grid: no drift
        if when <= loop.time():  # late (a slow callback): the next turn of the loop
            self._handle = loop.call_soon(self._tick)
        else:
            self._handle = loop.call_at(when, self._tick)

    def _tick(self) -> None:
        self._handle = None
        if self._cancelled or self._node.closed:
            return
        self._count += 1
        try:
            out = self._callback()
        except Exception:
            self._node.log.exception("timer callback failed")
            out = None
        if inspect.isawaitable(out):
            self._task = self._node.spawn(self._finish(out), name=f"{self._node.name}:timer")
        else:
            self._sleep()

    async def _finish(self, out: Awaitable[Any]) -> None:
        try:
            await out
        except asyncio.CancelledError:
            raise
        except Exception:
            self._node.log.exception("timer callback failed")
        self._task = None
        self._sleep()


class Node(ABC):
    """One participant of the system: a module, the controller, a gatekeeper, ..."""

    name: str
    """The fully qualified node name, e.g. '/cyborg_idle'."""
    namespace: str
    clock: Clock
    log: logging.Logger
    random: random.Random
    """A random generator seeded from the system seed and the node name."""

    def __init__(self) -> None:
        self._tasks: set[asyncio.Task[Any]] = set()
        self._closed = False

    # -- transport-specific ------------------------------------------------
    @property
    @abstractmethod
    def loop(self) -> asyncio.AbstractEventLoop:
        """The event loop all of this node's callbacks run on; its time drives timers and sleep."""

    @abstractmethod
    def publisher(self, topic: str, msg_type: type[M], *, latch: bool = False) -> Publisher[M]:
        """Publish on `topic`; a latched topic hands its last message to late subscribers."""

    @abstractmethod
    def subscribe(
        self,
        topic: str,
        msg_type: type[M],
        callback: MessageCallback[M],
        *,
        queue_size: int = 100,
        latched: bool = False,
    ) -> Subscription:
        """Call `callback(msg, info)` for each message; the oldest are dropped past `queue_size`.

        `latched=True` asks for the last message a latching publisher (`latch=True`) kept,
        on joining late. Say it where the publisher latches: ROS 2 hands a kept message
        only to a reader that asks for it (and a reader that asks does not hear a publisher
        that does not latch); embedded and ROS 1 hand it to every subscriber. The
        controller's, the emotion's and the base's latched topics are known to every
        adapter (`cyborg.names`): there the flag may be left out."""

    @abstractmethod
    def serve(
        self,
        name: str,
        srv_type: type[ServiceSpec],
        handler: Callable[[Any], Any],
    ) -> ServiceServer:
        """Answer a service: `handler(request)` returns the response (or awaits it)."""

    @abstractmethod
    async def call(
        self, name: str, srv_type: type[ServiceSpec], request: Message, timeout: float = 5.0
    ) -> Any:
        """Call a service; raises ServiceUnavailable or ServiceError."""

    @abstractmethod
    def action_server(
        self,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        *,
        cancel_by_task: bool = True,
    ) -> ActionServer:
        """Serve an action. `execute(goal)` runs as a task per goal; its return value is
        the result (SUCCEEDED) unless it set another outcome itself. A cancel request
        cancels the task (PREEMPTED) unless `cancel_by_task` is False, in which case the
        execute code watches `goal.cancel_requested` and ends the goal itself."""

    @abstractmethod
    def action_client(self, name: str, action_type: type[ActionSpec]) -> ActionClient:
        """A client of action server `name` (resolved for this node), which need not exist yet."""

    @abstractmethod
    def get_param(self, name: str, default: Any = _MISSING) -> Any:
        """A parameter's value (a copy); KeyError when missing and no default is given."""

    @abstractmethod
    def set_param(self, name: str, value: Any) -> None:
        """Store `value` under `name` (resolved for this node); `get_param` then returns copies."""

    @abstractmethod
    def delete_param(self, name: str) -> None:
        """Remove a parameter; deleting one that does not exist is not an error."""

    @abstractmethod
    def resolve(self, name: str) -> str:
        """The absolute graph name of `name` for this node."""

    # -- shared loop helpers -------------------------------------------------
    def now(self) -> float:
        """Seconds on the node clock (simulated or wall)."""
        return self.clock.now()

    def datetime(self) -> _dt.datetime:
        """The clock as a local, naive datetime (what schedules compare against)."""
        return self.clock.datetime()

    async def sleep(self, seconds: float) -> None:
        """Sleep `seconds` of node time (simulated or wall); a negative delay does not wait."""
        await asyncio.sleep(max(0.0, seconds))

    def spawn(self, coro: Coroutine[Any, Any, T], name: str | None = None) -> asyncio.Task[T]:
        """Run `coro` as a task owned by this node: cancelled at shutdown, errors logged."""
        task = self.loop.create_task(coro, name=name)
        self._tasks.add(task)
        task.add_done_callback(self._task_done)
        if self._closed:
            task.cancel()  # a node that is shutting down starts nothing new
        return task

    def _task_done(self, task: asyncio.Task[Any]) -> None:
        self._tasks.discard(task)
        if task.cancelled() or getattr(task, "killed_at_shutdown", False):
            return
        exc = task.exception()
        if exc is not None:
            self.log.error("task %s failed: %r", task.get_name(), exc, exc_info=exc)

    def every(
        self, period: float, callback: Callable[[], Any], *, delay: float | None = None
    ) -> Timer:
        """Call `callback` every `period` seconds of node time (first after `delay`)."""
        if not period > 0:
            raise ValueError(f"timer period must be positive, got {period!r}")

        return Timer(self, period, callback, period if delay is None else delay)

    def call_later(self, delay: float, callback: Callable[[], Any]) -> asyncio.TimerHandle:
        """Call `callback` once after `delay` seconds of node time; its errors are logged and a
        returned coroutine is spawned. Cancel with the returned handle; a shutdown of the
        node cancels it too."""
        return self.loop.call_later(max(0.0, delay), self._guarded, callback)

    def _guarded(self, callback: Callable[[], Any]) -> None:
        if self._closed:  # a shut-down node does nothing more, as its timers do
            return
        try:
            out = callback()
            if inspect.iscoroutine(out):
                self.spawn(out)
        except Exception:
            self.log.exception("callback failed")

    def run_callback(self, callback: Callable[..., Any], *args: Any) -> None:
        """Run a user callback: log its errors, spawn it if it is a coroutine."""
        try:
            out = callback(*args)
        except Exception:
            self.log.exception("callback %s failed", getattr(callback, "__qualname__", callback))
            return
        if inspect.iscoroutine(out):
            self.spawn(out)

    @property
    def closed(self) -> bool:
        """True once `shutdown` began; `spawn` cancels new tasks from then on."""
        return self._closed

    def shutdown(self) -> None:
        """Close everything the node opened and cancel its tasks."""
        if self._closed:
            return
        self._closed = True
        self._close_transport()
        for task in list(self._tasks):
            task.cancel()

    @abstractmethod
    def _close_transport(self) -> None: ...

    async def wait_until(
        self, predicate: Callable[[], bool], timeout: float, poll: float = 0.01
    ) -> bool:
        """Poll `predicate` on the node clock; True as soon as it holds, False on timeout."""
        deadline = self.loop.time() + timeout
        while not predicate():
            if self.loop.time() >= deadline:
                return False
            await asyncio.sleep(poll)
        return True


@contextlib.contextmanager
def suppress_cancel() -> Any:  # pragma: no cover - convenience for modules
    """A `with` block that ends quietly when its task is cancelled: the cancel is swallowed."""
    try:
        yield
    except asyncio.CancelledError:
        pass
