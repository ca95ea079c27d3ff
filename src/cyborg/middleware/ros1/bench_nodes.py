"""Processes of the ROS benchmark (`cyborg bench ros`): `python -m ... KIND [ARGS]`.

Two states `a` and `b`, each an action server that runs until it is cancelled;
the event `to_b` / `to_a` switches between them. The driver publishes the
event and times, on its own monotonic clock, until the other server's status
topic shows a new goal ACTIVE: the preemption of the running goal and the start
of the next, as the controller experiences it. The driver is plain rospy and
is the same for both systems, so they are timed the same way.

- `our_servers`: the two servers on the node API's ROS adapter.
- `stock_servers`: the two servers with actionlib's SimpleActionServer.
- `stock_controller`: a minimal controller on SimpleActionClient doing what the
  thesis's controller did per transition: cancel, wait for the result, write
  `/state_resources`, publish the state change, send the next goal.
- `minimal_controller`: the same steps on the node API's ROS adapter.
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

from cyborg.middleware.ros1.build.generated import use_generated_classes
from cyborg.names import REGISTER_EVENT, STATE_CHANGE, STATE_RESOURCES

STATES = ("a", "b")
SWITCH_TIMEOUT = 2.0


def action_name(state: str) -> str:
    return f"/cyborg_bench_{state}/run"


BEHAVIOUR = f"""version: 1
initial: a
states:
  a:
    action: {action_name("a").lstrip("/")}
    transitions: {{to_b: b, aborted: a}}
  b:
    action: {action_name("b").lstrip("/")}
    transitions: {{to_a: a, aborted: a}}
"""


def our_servers() -> None:
    from cyborg.middleware.ros1.node import RosProcess
    from cyborg.msgs.cyborg_controller import StateMachineAction

    process = RosProcess("cyborg_bench_servers", sim_time=False)

    async def run_until_cancelled(goal: Any) -> None:
        await asyncio.Event().wait()

    for state in STATES:
        process.node.action_server(action_name(state), StateMachineAction, run_until_cancelled)
    process.run_forever()


class _StockServer:
    """A SimpleActionServer whose goal runs until preempted (woken by the preempt callback,
    so the module itself adds no polling delay: what is measured is actionlib's)."""

    def __init__(self, state: str) -> None:
        import actionlib

        use_generated_classes()
        from cyborg_controller.msg import StateMachineAction

        self._preempted = threading.Event()
        self.server = actionlib.SimpleActionServer(
            action_name(state), StateMachineAction, self.execute, auto_start=False
        )
        self.server.register_preempt_callback(self._preempted.set)
        self.server.start()

    def execute(self, goal: Any) -> None:
        import rospy
        from cyborg_controller.msg import StateMachineResult

        while not self.server.is_preempt_requested() and not rospy.is_shutdown():
            self._preempted.wait(0.5)
            self._preempted.clear()
        self.server.set_preempted(StateMachineResult("preempted", ""))


def stock_servers() -> None:
    import rospy

    rospy.init_node("cyborg_bench_servers")
    servers = [_StockServer(state) for state in STATES]
    rospy.spin()
    del servers


def stock_controller() -> None:
    import actionlib
    import rospy
    from std_msgs.msg import String

    use_generated_classes()
    from cyborg_controller.msg import StateMachineAction, StateMachineGoal, SystemState

    rospy.init_node("cyborg_controller")
    state_pub = rospy.Publisher(STATE_CHANGE, SystemState, queue_size=10, latch=True)
    clients = {s: actionlib.SimpleActionClient(action_name(s), StateMachineAction) for s in STATES}
    for client in clients.values():
        client.wait_for_server(rospy.Duration(10))
    current = ["a"]
    lock = threading.Lock()
    clients["a"].send_goal(StateMachineGoal("", "", "a", "EXECUTE"))

    def on_event(msg: Any) -> None:
        target = msg.data.removeprefix("to_")
        with lock:
            if target not in clients or target == current[0]:
                return
            previous = current[0]
            clients[previous].cancel_goal()
            clients[previous].wait_for_result(rospy.Duration(SWITCH_TIMEOUT))
            # what the thesis's controller did on entering a state, as ours does
            rospy.set_param(STATE_RESOURCES, {})
            state_pub.publish(SystemState(msg.data, previous, target))
            clients[target].send_goal(StateMachineGoal(previous, msg.data, target, "EXECUTE"))
            current[0] = target

    rospy.Subscriber(REGISTER_EVENT, String, on_event, queue_size=100)
    rospy.spin()


def minimal_controller() -> None:
    """The stock controller's steps on the node API's adapter: isolates the actionlib
    implementation from the real controller's own work."""
    from cyborg.middleware.ros1.node import RosProcess
    from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineGoal, SystemState
    from cyborg.msgs.std_msgs import String

    process = RosProcess("cyborg_controller", sim_time=False)
    node = process.node
    state_pub = node.publisher(STATE_CHANGE, SystemState, latch=True)
    clients = {s: node.action_client(action_name(s), StateMachineAction) for s in STATES}
    current: dict[str, Any] = {}
    events: asyncio.Queue[str] = asyncio.Queue()

    async def run() -> None:
        for client in clients.values():
            await client.wait_for_server(10.0)
        current["a"] = clients["a"].send_goal(StateMachineGoal("", "", "a", "EXECUTE"))
        while True:
            event = await events.get()
            target = event.removeprefix("to_")
            if target not in clients or target in current:
                continue
            ((previous, goal),) = current.items()
            goal.cancel()
            await goal.wait_done(SWITCH_TIMEOUT)
            node.set_param(STATE_RESOURCES, {})
            state_pub.publish(SystemState(event, previous, target))
            current.clear()
            current[target] = clients[target].send_goal(
                StateMachineGoal(previous, event, target, "EXECUTE")
            )

    node.subscribe(REGISTER_EVENT, String, lambda m, i: events.put_nowait(m.data))
    node.spawn(run())
    process.run_forever()


def driver(count: int) -> None:
    import rospy
    from actionlib_msgs.msg import GoalStatus, GoalStatusArray
    from std_msgs.msg import String

    rospy.init_node("cyborg_bench_driver")
    seen: dict[str, set[str]] = {s: set() for s in STATES}
    fresh: dict[str, threading.Event] = {s: threading.Event() for s in STATES}
    stamps: dict[str, float] = {}

    def on_status(msg: Any, state: str) -> None:
        now = time.monotonic()
        for status in msg.status_list:
            if status.status == GoalStatus.ACTIVE and status.goal_id.id not in seen[state]:
                seen[state].add(status.goal_id.id)
                stamps[state] = now
                fresh[state].set()

    for state in STATES:
        rospy.Subscriber(
            action_name(state) + "/status", GoalStatusArray, on_status, state, tcp_nodelay=True
        )
    events = rospy.Publisher(REGISTER_EVENT, String, queue_size=100)
    deadline = time.monotonic() + 30.0
    while not fresh["a"].is_set():  # the controller's first goal: the system is up
        if time.monotonic() > deadline or rospy.is_shutdown():
            print(json.dumps({"error": "the system did not come up"}), flush=True)
            return
        time.sleep(0.01)
    while events.get_num_connections() == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.5)
    latencies: list[float] = []
    missed = 0
    current = "a"
    rng = random.Random(1)
    warm_up = 2  # the first switches connect the controller's clients: not timed
    for i in range(count + warm_up):
        target = "b" if current == "a" else "a"
        fresh[target].clear()
        start = time.monotonic()
        events.publish(String(f"to_{target}"))
        if fresh[target].wait(SWITCH_TIMEOUT):
            if i >= warm_up:
                latencies.append((stamps[target] - start) * 1000.0)
        elif i >= warm_up:
            missed += 1
        # a miss too: the controller may have switched and been seen late (a paused
        # process): keep sending the same event and every later one would be invalid
        current = target
        time.sleep(rng.uniform(0.01, 0.04))  # do not lock on to the servers' heartbeat
    print(json.dumps({"latencies_ms": latencies, "missed": missed}), flush=True)


if __name__ == "__main__":
    kind, *rest = sys.argv[1:]
    if kind == "driver":
        driver(int(rest[0]))
    else:
        {
            "our_servers": our_servers,
            "stock_servers": stock_servers,
            "stock_controller": stock_controller,
            "minimal_controller": minimal_controller,
        }[kind]()
