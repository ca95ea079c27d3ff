"""The node API on ROS 2: one process, one rclpy context and asyncio loop, an executor per node.

`Ros2Process` creates the rclpy context and node once per process and spins the
node's `SingleThreadedExecutor` on a background thread (`NodeExecutor`). A composed
process (`cyborg ros2 up --compose`) adds more nodes to it (`add_node`): each its own
rclpy node in the graph with its own executor, all on the one context (one DDS
participant) and loop.
Everything rclpy delivers (messages, service requests, action traffic, `/clock`)
is handed to the loop with `call_soon_threadsafe`, so module code runs exactly as
on the embedded middleware and on ROS 1.

No executor callback blocks: one that needs the loop's answer (a service
request, an action goal's outcome) is a coroutine awaiting an rclpy future that
the loop completes (`settle`), which also wakes the executor. rclpy's
`MultiThreadedExecutor` was measured on this path (docs/ros2.md): it spins its
wait set on every worker hand-off and took a published message 30 ms at the
median and over 600 ms at p99 to deliver, against 0.14 / 0.4 ms single-threaded.

Parameters: ROS 2 has no global parameter server. `set_param` sets the value
in this process, publishes it on the transient-local topic
`/cyborg/parameters` (JSON, every node follows it and a node that joins late
gets the values at once) and declares it as a parameter of this rclpy node
(so `/state_resources` is the controller's parameter `state_resources`).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import contextlib
import copy
import json
import signal
import sys
import threading
import time
from collections.abc import Coroutine
from typing import Any, TypeVar

from cyborg.errors import NotAvailableError
from cyborg.middleware.loop_process import LoopProcess
from cyborg.middleware.ros2.actions import Ros2ActionClient, Ros2ActionServer
from cyborg.middleware.ros2.convert import service_class
from cyborg.middleware.ros2.node_executor import NodeExecutor
from cyborg.middleware.ros2.qos import topic_qos
from cyborg.middleware.ros2.services import Ros2ServiceServer, call_service
from cyborg.middleware.ros2.topics import Ros2Publisher, Ros2Subscription, SenderNames
from cyborg.middleware.sim_loop import SimTimeLoop
from cyborg.middleware.threaded_node import ThreadedNode
from cyborg.msgs.base import ServiceSpec
from cyborg.names import CLOCK, PARAMETERS
from cyborg.node.api import _MISSING

T = TypeVar("T")

PARAMETER_FETCH_TIMEOUT = 0.2
"""Longest `get_param` asks the value's setter for it (wall seconds), else the cached value."""
PARAMETER_SETTLE_TIMEOUT = 1.0
"""Longest `get_param` of an unknown name waits for parameter writers still being matched."""
DISCOVERY_GRACE = 2.0
"""Wall seconds from a process's first node in which an unknown parameter is not yet taken
for unset: before its participant has found the others, no writer is even known to wait for
(a module reading at its start what the controller set long before got the default). A
newcomer finds a running participant by that one's next announcement, once a second with
cyborg's DDS profile: measured in a private namespace, up to 1.1 s after the first node was
made (idle or with the cores busy); two announcement periods leave a margin."""


class Ros2Unavailable(NotAvailableError):
    """rclpy is not importable here (not the ROS 2 venv), or the node cannot start: a
    user's to fix, so the CLI prints it as one line."""


def ros2_installed() -> bool:
    try:
        import rclpy.action  # noqa: F401
        import std_msgs.msg  # noqa: F401
    except ImportError:
        return False
    return True


def split_name(name: str) -> tuple[str, str]:
    """'/ns/a/name' -> ('/ns/a', 'name'); 'name' -> ('/', 'name')."""
    namespace, _, base = name.strip("/").rpartition("/")
    return "/" + namespace, base


class Ros2Node(ThreadedNode):
    """A node of a ROS 2 process: its own rclpy node and executor on the process's context
    and loop (a process has one; a composed process one per module, `Ros2Process.add_node`)."""

    publisher_class = Ros2Publisher
    subscription_class = Ros2Subscription
    service_server_class = Ros2ServiceServer
    action_server_class = Ros2ActionServer
    action_client_class = Ros2ActionClient
    _call_service = staticmethod(call_service)

    def __init__(self, process: Ros2Process, seed: int, spin: NodeExecutor) -> None:
        rcl = spin.rcl
        super().__init__(process, rcl.get_fully_qualified_name(), rcl.get_namespace(), seed)
        self.process: Ros2Process = process
        self.rcl = rcl
        self.spin = spin
        """This node's executor and callback groups (`in_order`, `reentrant`)."""
        self.senders = SenderNames(self.rcl)
        self._clients: dict[str, Any] = {}
        self._params: dict[str, Any] = {}
        self._origins: dict[str, str] = {}
        """Which node set each parameter last (it has it as its own ROS 2 parameter)."""
        self._param_clients: dict[str, Any] = {}
        self._params_lock = threading.Lock()
        self._param_pub = self.rcl.create_publisher(
            _string_class(), PARAMETERS, topic_qos(PARAMETERS, publisher=True)
        )
        self._param_sub = self.rcl.create_subscription(
            _string_class(),
            PARAMETERS,
            self._on_param,
            topic_qos(PARAMETERS, publisher=False),
            callback_group=spin.in_order,
        )

    # -- threads ------------------------------------------------------------
    async def await_loop(self, coro: Coroutine[Any, Any, T]) -> T:
        """From an executor callback (a coroutine): run `coro` on the loop and await its
        result without holding the executor's thread."""
        done = self.spin.future()

        def settle(loop_future: concurrent.futures.Future[T]) -> None:
            self.spin.settle(done, loop_future)

        asyncio.run_coroutine_threadsafe(coro, self.loop).add_done_callback(settle)
        result: T = await done  # rclpy's future raises the coroutine's error here
        return result

    async def bridge(self, rcl_future: Any) -> Any:
        """Await an rclpy future on the loop."""
        future: asyncio.Future[Any] = self.loop.create_future()

        def settle(done: Any) -> None:
            if future.done():
                return
            if done.cancelled():
                future.cancel()
                return
            exc = done.exception()
            if exc is not None:
                future.set_exception(exc)
            else:
                future.set_result(done.result())

        def on_done(done: Any) -> None:  # the executor's thread
            with contextlib.suppress(RuntimeError):
                self.loop.call_soon_threadsafe(settle, done)

        rcl_future.add_done_callback(on_done)
        return await future

    # -- node API ---------------------------------------------------------------
    def service_client(self, name: str, srv_type: type[ServiceSpec]) -> Any:
        """One rclpy client per service name, kept for the node's life."""
        client = self._clients.get(name)
        if client is None:
            client = self.rcl.create_client(
                service_class(srv_type), name, callback_group=self.spin.reentrant
            )
            self._clients[name] = client
        return client

    # -- parameters ---------------------------------------------------------------
    def get_param(self, name: str, default: Any = _MISSING) -> Any:
        resolved = self.resolve(name)
        with self._params_lock:
            origin = self._origins.get(resolved)
        if origin is None and (self._params_unsettled() or self._discovering()):
            # a setter's transient-local values are on their way (discovery lags at start-up)
            self._wait_for_params(resolved)
            with self._params_lock:
                origin = self._origins.get(resolved)
        if origin is not None and origin != self.name:
            neighbour = self.process.node_named(origin)
            if neighbour is None:
                fresh = self._fetch(origin, resolved)
            else:
                fresh = neighbour.own_param(resolved)

            if fresh is not _MISSING:
                with self._params_lock:
                    self._params[resolved] = fresh
        with self._params_lock:
            if resolved in self._params:
                return copy.deepcopy(self._params[resolved])
        if default is _MISSING:
            raise KeyError(resolved)
        return default

    def set_param(self, name: str, value: Any) -> None:
        resolved = self.resolve(name)
        text = json.dumps({"name": resolved, "value": value, "origin": self.name})
        with self._params_lock:
            self._params[resolved] = copy.deepcopy(value)
            self._origins[resolved] = self.name
        self._declare(resolved, json.dumps(value))  # first: a reader told by the topic may ask
        self._publish_param(text)

    def _publish_param(self, text: str) -> None:
        self._param_pub.publish(_string_class()(data=text))

    def delete_param(self, name: str) -> None:
        resolved = self.resolve(name)
        with self._params_lock:
            self._params.pop(resolved, None)
            self._origins.pop(resolved, None)
        with contextlib.suppress(Exception):
            self.rcl.undeclare_parameter(_local_name(resolved))
        text = json.dumps({"name": resolved, "deleted": True, "origin": self.name})
        self._publish_param(text)

    def own_param(self, resolved: str) -> Any:
        """A value this node set (a neighbour in a composed process reads it without a round
        trip: the setter's own value, as `_fetch` would get it), or _MISSING."""
        with self._params_lock:
            if self._origins.get(resolved) != self.name:
                return _MISSING
            return copy.deepcopy(self._params.get(resolved, _MISSING))

    def _fetch(self, origin: str, resolved: str) -> Any:
        """The value as its setter has it now (its ROS 2 parameter), or _MISSING.

        The topic alone would let a message the setter published after the value (the
        controller's state_change after the state resources) overtake it: the gatekeepers
        re-read on state_change, so they ask the setter, as ROS 1 nodes ask the parameter
        server. Blocks the loop for one service round trip (the executor's thread answers)."""
        from rcl_interfaces.msg import ParameterType
        from rcl_interfaces.srv import GetParameters

        client = self._param_client(origin)
        # a client made a moment ago has not found its server yet: give discovery the budget
        if not client.service_is_ready() and not client.wait_for_service(PARAMETER_FETCH_TIMEOUT):
            return _MISSING
        done = threading.Event()
        future = client.call_async(GetParameters.Request(names=[_local_name(resolved)]))
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(PARAMETER_FETCH_TIMEOUT):
            return _MISSING
        try:
            values = future.result().values
        except Exception:
            return _MISSING
        if not values or values[0].type != ParameterType.PARAMETER_STRING:
            return _MISSING
        try:
            return json.loads(values[0].string_value)
        except ValueError:
            return _MISSING

    def _discovering(self) -> bool:
        """The process is in its `DISCOVERY_GRACE`: writers may exist it does not know yet."""
        return time.monotonic() < self.process.started + DISCOVERY_GRACE

    def _params_unsettled(self) -> bool:
        """Some parameter writer the graph knows has not matched our reader yet."""
        try:
            known = self.rcl.count_publishers(PARAMETERS)
            return bool(self._param_sub.get_publisher_count() < known)
        except Exception:  # shutting down
            return False

    def _wait_for_params(self, resolved: str) -> None:
        """Block (at most PARAMETER_SETTLE_TIMEOUT wall seconds) until `resolved` arrives
        or every known parameter writer has matched and had a moment to deliver, and the
        process is past its `DISCOVERY_GRACE`."""
        grace_ends = self.process.started + DISCOVERY_GRACE
        deadline = max(time.monotonic() + PARAMETER_SETTLE_TIMEOUT, grace_ends)
        settled_at: float | None = None
        while time.monotonic() < deadline:
            with self._params_lock:
                if resolved in self._origins:
                    return
            if time.monotonic() >= grace_ends and not self._params_unsettled():
                settled_at = settled_at or time.monotonic()
                if time.monotonic() - settled_at > 0.05:  # matched: the history follows
                    return
            time.sleep(0.005)

    def _param_client(self, origin: str) -> Any:
        """The GetParameters client of `origin`'s node, made once (from either thread)."""
        from rcl_interfaces.srv import GetParameters

        with self._params_lock:
            client = self._param_clients.get(origin)
            if client is None:
                client = self.rcl.create_client(
                    GetParameters,
                    f"{origin}/get_parameters",
                    callback_group=self.spin.reentrant,
                )
                self._param_clients[origin] = client
        return client

    def _declare(self, resolved: str, text: str) -> None:
        """The value as a parameter of this rclpy node (`/state_resources` -> `state_resources`)."""
        from rclpy.parameter import Parameter

        local = _local_name(resolved)
        try:
            if self.rcl.has_parameter(local):
                self.rcl.set_parameters([Parameter(local, Parameter.Type.STRING, text)])
            else:
                self.rcl.declare_parameter(local, text)
        except Exception as exc:  # a name ROS 2 does not allow: the topic still carries it
            self.log.debug("parameter %s not declared: %r", local, exc)

    def _on_param(self, msg: Any) -> None:  # the executor's thread
        try:
            data = json.loads(msg.data)
            name = str(data["name"])
        except (ValueError, KeyError, TypeError):
            self.log.warning("ignored a malformed parameter message")
            return
        if data.get("origin") == self.name:
            return  # our own, applied when we set it
        origin = ""
        with self._params_lock:
            if data.get("deleted"):
                self._params.pop(name, None)
                self._origins.pop(name, None)
            else:
                self._params[name] = data.get("value")
                self._origins[name] = origin = str(data.get("origin", ""))
        if origin:
            try:  # now, so it has found its server when a fetch needs it
                self._param_client(origin)
            except Exception as exc:  # not a node name: fetches fall back to the topic's value
                self.log.debug("no parameter client for %r: %r", origin, exc)


def _local_name(resolved: str) -> str:
    """A graph name as a ROS 2 parameter name: `/state_resources` -> `state_resources`."""
    return resolved.strip("/").replace("/", ".")


def _string_class() -> Any:
    from std_msgs.msg import String

    return String


COMPOSED_SWITCH_INTERVAL = 0.0005
"""The interpreter's thread switch interval, in seconds, in a process of more than one node
(Python's default is 0.005). A composed process runs a thread per node's executor beside
the loop, and a message's way from the wire to a module and back hops between them several
times; a thread woken by rcl while another holds the GIL waits up to the interval for it.
In one composed process those waits add up where separate processes run side by side:
`cyborg bench ros2`'s composed event-to-active p99 (docs/ros2.md, "Composition")."""


class Ros2Process(LoopProcess):
    """rclpy's node for this process, its executor's thread and the asyncio loop.

    `sim_time=True` follows `/clock` (and sets the node's `use_sim_time`); False or
    None is wall time (ROS 2 has no global `use_sim_time`: the launcher passes it).
    """

    def __init__(
        self,
        node_name: str,
        *,
        sim_time: bool | None = None,
        seed: int = 0,
        clock_timeout: float = 30.0,
        domain_id: int | None = None,
    ) -> None:
        if not ros2_installed():
            raise Ros2Unavailable(
                "ROS 2 (rclpy) is not installed in this Python: run `cyborg ros2 setup` and use "
                "its interpreter (see docs/ros2.md)"
            )
        import rclpy
        from rclpy.context import Context

        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id, signal_handler_options=_no_signals())
        simulated = bool(sim_time)
        self._sim_time = simulated
        self._spins: list[NodeExecutor] = []
        """Every node's executor, in the order the nodes were made (each holds its node)."""
        try:
            first = self._open_node(node_name)
        except Ros2Unavailable:
            self.context.try_shutdown()
            raise
        self.rcl = first.rcl
        self.started = time.monotonic()
        """When this process's participant (made with its first node) began discovering the
        others (`DISCOVERY_GRACE`)."""
        self.node_name = self.rcl.get_fully_qualified_name()
        self.action_servers: list[Ros2ActionServer] = []
        self.loop: asyncio.AbstractEventLoop
        if simulated:
            loop = SimTimeLoop()
            self.loop = loop
        else:
            self.loop = asyncio.new_event_loop()
        if simulated:
            self._follow_clock(loop, first)
        if simulated and not loop.ticking.wait(clock_timeout):
            self._stop_rclpy()
            # starting at time 0 and jumping to the first stamp later would make every
            # periodic timer race through the ticks in between: refuse instead
            raise Ros2Unavailable(
                f"use_sim_time is set but nothing published /clock within "
                f"{clock_timeout:.0f} s (start `cyborg ros2 clock` or a simulator)"
            )
        self.node: Ros2Node = Ros2Node(self, seed, first)
        self.nodes: list[Ros2Node] = [self.node]
        """Every node of this process, the first one `node` (more: `add_node`)."""
        self._stopping = False

    def _open_node(self, node_name: str) -> NodeExecutor:
        """An rclpy node on this process's context, with the parameters and services every
        node of the system has (`use_sim_time`, the parameter services), spinning on its
        own executor."""
        import rclpy
        from rclpy.parameter import Parameter

        namespace, base = split_name(node_name)
        sim_time = Parameter("use_sim_time", Parameter.Type.BOOL, self._sim_time)
        try:
            rcl = rclpy.create_node(
                base,
                namespace=namespace,
                context=self.context,
                parameter_overrides=[sim_time],
                start_parameter_services=True,
            )
        except Exception as exc:
            raise Ros2Unavailable(f"cannot create the ROS 2 node {node_name!r}: {exc}") from exc
        spin = NodeExecutor(self.context, rcl)
        self._spins.append(spin)
        return spin

    def add_node(self, node_name: str, seed: int = 0) -> Ros2Node:
        """Another node in this process (composition): its own name, topics, services,
        actions and parameters in the graph, and its own executor, on this process's context
        and loop."""
        node = Ros2Node(self, seed, self._open_node(node_name))
        self.nodes.append(node)
        if sys.getswitchinterval() > COMPOSED_SWITCH_INTERVAL:
            sys.setswitchinterval(COMPOSED_SWITCH_INTERVAL)
        return node

    def node_named(self, name: str) -> Ros2Node | None:
        """The node of this process with the fully qualified `name`, if there is one."""
        return next((n for n in self.nodes if n.name == name), None)

    def _follow_clock(self, loop: SimTimeLoop, spin: NodeExecutor) -> None:
        from rosgraph_msgs.msg import Clock as ClockMsg

        def on_clock(msg: Any) -> None:
            loop.advance(float(msg.clock.sec) + float(msg.clock.nanosec) * 1e-9)

        self._clock_sub = self.rcl.create_subscription(
            ClockMsg,
            CLOCK,
            on_clock,
            topic_qos(CLOCK, publisher=False),
            callback_group=spin.in_order,
        )

    def _stop_rclpy(self) -> None:
        for spin in self._spins:
            spin.shutdown()
        for spin in reversed(self._spins):
            with contextlib.suppress(Exception):
                spin.rcl.destroy_node()
        with contextlib.suppress(Exception):
            self.context.try_shutdown()
        for spin in self._spins:
            spin.join(timeout=2.0)

    def shutdown(self) -> None:
        """Close the node, let cancellations run, stop rclpy and close the loop."""
        if self._stopping:
            return
        self._stopping = True
        for sig in (signal.SIGTERM, signal.SIGINT):  # a second signal must not stop the
            with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):  # clean-up
                self.loop.remove_signal_handler(sig)
                signal.signal(sig, signal.SIG_IGN)
        for node in reversed(self.nodes):
            node.shutdown()
        # wall-bounded: under a stopped /clock the loop's own timeouts never end
        self._cancel_tasks(_settle, RuntimeError)
        for server in self.action_servers:
            server.abandon()
        time.sleep(0.05)  # final results and statuses leave (the executor) before the node
        self._stop_rclpy()
        self._close_loop()


async def _settle(tasks: list[asyncio.Task[Any]]) -> None:
    """Let cancelled tasks run their clean-up: a few loop rounds, not loop time."""
    for _ in range(20):
        if all(t.done() for t in tasks):
            return
        await asyncio.sleep(0)


def _no_signals() -> Any:
    """rclpy must not install its own SIGINT handler: the loop handles signals."""
    from rclpy.signals import SignalHandlerOptions

    return SignalHandlerOptions.NO
