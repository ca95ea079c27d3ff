"""Processes of the ROS 2 benchmark (`cyborg bench ros2`): `python -m ... KIND [ARGS]`,
run with the ROS 2 env's interpreter inside the benchmark's private network namespace.

As the ROS 1 benchmark (`cyborg.middleware.ros1.bench_nodes`): two states `a` and `b`,
each an action server whose goal runs until it is canceled; the event `to_b` / `to_a` switches. The
driver (plain rclpy, the same for both systems) publishes the event and times, on its own
monotonic clock, until the other server's status shows a new goal EXECUTING.

- `our_servers`: the two servers on the node API's ROS 2 adapter (the real controller
  node runs beside them: `cyborg ros2 node controller --behaviour bench.yaml`); composed,
  `start_servers` is a plugin in the controller's process, with `idle_module`s beside.
- `stock_servers`: the two servers with plain `rclpy.action.ActionServer`.
- `stock_controller`: a minimal controller on `rclpy.action.ActionClient` doing what the
  thesis's controller did per transition: cancel, wait for the result, publish the state
  resources, publish the state change, send the next goal.
- `driver N`: N switches; prints one JSON line {"latencies_ms": [...], "missed": k}.
"""

from __future__ import annotations

import asyncio
import json
import random
import sys
import threading
import time
from typing import Any

from cyborg.middleware.ros1.bench_nodes import BEHAVIOUR, STATES, SWITCH_TIMEOUT, action_name
from cyborg.names import PARAMETERS, REGISTER_EVENT, STATE_CHANGE, STATE_RESOURCES

__all__ = ["BEHAVIOUR"]
_EXECUTING = 2


def start_servers(node: Any) -> list[Any]:
    """The two states' servers on `node` (a plugin's start function: the composed variant
    runs them beside the controller, `ros2 node cyborg_bench_servers=...,controller`)."""
    from cyborg.msgs.cyborg_controller import StateMachineAction

    async def run_until_canceled(goal: Any) -> None:
        await asyncio.Event().wait()

    return [
        node.action_server(action_name(state), StateMachineAction, run_until_canceled)
        for state in STATES
    ]


def idle_module(node: Any) -> list[Any]:
    """A module that does nothing (a plugin's start function): the composed variant fills
    its process with these up to the fifteen nodes of a composed robot, each with what
    every node has (parameter services, the parameter topic), so the process's executors
    hold what they would on a robot."""
    return []


def our_servers() -> None:
    from cyborg.middleware.ros2.node import Ros2Process

    process = Ros2Process("cyborg_bench_servers", sim_time=False)
    start_servers(process.node)
    process.run_forever()


def _spin(node: Any) -> None:
    import rclpy
    from rclpy.executors import MultiThreadedExecutor

    executor = MultiThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass


def stock_servers() -> None:
    import rclpy
    from cyborg_controller.action import StateMachine
    from rclpy.action import ActionServer, CancelResponse, GoalResponse
    from rclpy.callback_groups import ReentrantCallbackGroup

    rclpy.init()
    node = rclpy.create_node("cyborg_bench_servers")
    group = ReentrantCallbackGroup()

    def execute(goal_handle: Any) -> Any:
        while not goal_handle.is_cancel_requested:
            time.sleep(0.001)  # rclpy has no cancel callback that wakes execute: it polls
        goal_handle.canceled()
        return StateMachine.Result(status="preempted", message="")

    servers = [
        ActionServer(node, StateMachine, action_name(state), execute_callback=execute,
                     goal_callback=lambda g: GoalResponse.ACCEPT,
                     cancel_callback=lambda g: CancelResponse.ACCEPT, callback_group=group)
        for state in STATES
    ]  # fmt: skip
    _spin(node)
    del servers


def stock_controller() -> None:
    import rclpy
    from cyborg_controller.action import StateMachine
    from cyborg_controller.msg import SystemState
    from rclpy.action import ActionClient
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    rclpy.init()
    node = rclpy.create_node("cyborg_controller")
    group = ReentrantCallbackGroup()
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    state_pub = node.create_publisher(SystemState, STATE_CHANGE, latched)
    params = node.create_publisher(String, PARAMETERS, 10)
    clients = {s: ActionClient(node, StateMachine, action_name(s), callback_group=group)
               for s in STATES}  # fmt: skip
    for client in clients.values():
        client.wait_for_server(timeout_sec=10)
    lock = threading.Lock()
    current: dict[str, Any] = {}

    def send(state: str, previous: str, event: str) -> None:
        goal = StateMachine.Goal(previous_state=previous, event=event, current_state=state)
        done = threading.Event()
        holder: dict[str, Any] = {}

        def accepted(future: Any) -> None:
            holder["handle"] = future.result()
            done.set()

        clients[state].send_goal_async(goal).add_done_callback(accepted)
        current.clear()
        current[state] = (done, holder)

    def on_event(msg: Any) -> None:
        target = msg.data.removeprefix("to_")
        with lock:
            if target not in clients or target in current:
                return
            ((previous, (accepted, holder)),) = current.items()
            if accepted.wait(SWITCH_TIMEOUT):
                handle = holder["handle"]
                finished = threading.Event()
                handle.get_result_async().add_done_callback(lambda _f: finished.set())
                handle.cancel_goal_async()
                finished.wait(SWITCH_TIMEOUT)
            params.publish(String(data=json.dumps({"name": STATE_RESOURCES, "value": {}})))
            state_pub.publish(
                SystemState(event=msg.data, from_system_state=previous, to_system_state=target)
            )
            send(target, previous, msg.data)

    with lock:
        send("a", "", "")
    node.create_subscription(String, REGISTER_EVENT, on_event, 100,
                             callback_group=group)  # fmt: skip
    _spin(node)


def driver(count: int) -> None:
    import rclpy
    from action_msgs.msg import GoalStatusArray
    from rclpy.action.client import qos_profile_action_status_default
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import String

    rclpy.init()
    node = rclpy.create_node("cyborg_bench_driver")
    seen: dict[str, set[bytes]] = {s: set() for s in STATES}
    fresh: dict[str, threading.Event] = {s: threading.Event() for s in STATES}
    stamps: dict[str, float] = {}

    def on_status(msg: Any, state: str) -> None:
        now = time.monotonic()
        for status in msg.status_list:
            key = bytes(status.goal_info.goal_id.uuid)
            if status.status == _EXECUTING and key not in seen[state]:
                seen[state].add(key)
                stamps[state] = now
                fresh[state].set()

    for state in STATES:
        node.create_subscription(
            GoalStatusArray, action_name(state) + "/_action/status",
            lambda m, s=state: on_status(m, s), qos_profile_action_status_default,
        )  # fmt: skip
    events = node.create_publisher(String, REGISTER_EVENT, 100)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True).start()
    deadline = time.monotonic() + 60.0
    while not fresh["a"].is_set():  # the controller's first goal: the system is up
        if time.monotonic() > deadline:
            print(json.dumps({"error": "the system did not come up"}), flush=True)
            return
        time.sleep(0.01)
    while events.get_subscription_count() == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.5)
    latencies: list[float] = []
    missed = 0
    current = "a"
    rng = random.Random(1)
    warm_up = 2
    for i in range(count + warm_up):
        target = "b" if current == "a" else "a"
        fresh[target].clear()
        start = time.monotonic()
        events.publish(String(data=f"to_{target}"))
        if fresh[target].wait(SWITCH_TIMEOUT):
            if i >= warm_up:
                latencies.append((stamps[target] - start) * 1000.0)
        elif i >= warm_up:
            missed += 1
        # a miss too: the controller may have switched and been seen late (a paused
        # process): keep sending the same event and every later one would be invalid
        current = target
        time.sleep(rng.uniform(0.01, 0.04))
    print(json.dumps({"latencies_ms": latencies, "missed": missed}), flush=True)
    executor.shutdown(timeout_sec=1.0)


if __name__ == "__main__":
    kind, *rest = sys.argv[1:]
    if kind == "driver":
        driver(int(rest[0]))
    else:
        {"our_servers": our_servers, "stock_servers": stock_servers,
         "stock_controller": stock_controller}[kind]()  # fmt: skip
