"""Peer nodes for the ROS tests, each run as its own process: `peers.py KIND [ARGS]`.

- `echo [--sim-time]`: our adapter; republishes `/peer/in` on `/peer/out` as "<sender>|<data>",
  serves `/peer/srv` and the action `/peer/act` (succeeds after the goal's
  `event` seconds, a float; honours cancel), and `/peer/now` answers node.now().
- `stock_server`: stock actionlib SimpleActionServer on `/stock/act` (same behaviour).
- `stock_client URI_OF_ACTION [SECONDS]`: stock SimpleActionClient; sends one goal to
  the action (its `event` is SECONDS, 0.05 unless given), prints `SENT`, then
  `RESULT <state> <status> <message>` and exits.
- `forgetful`: a raw action server on `/forgetful/act` that keeps publishing status at
  10 Hz but lists each goal only for the goal's `event` seconds (0: never), ACTIVE,
  and then forgets it: no result, no further status for it.
- `thesis_module NODE ACTION LINE`: a module written for the robot's original controller,
  plain rospy as the thesis's modules are: node NODE serves ACTION with a stock
  SimpleActionServer, says LINE through the speaker gatekeeper, checks for preemption
  every 0.1 s and succeeds after 1 s.
"""

from __future__ import annotations

import asyncio
import sys
import threading


def echo(*flags: str) -> None:
    from cyborg.middleware.ros1.node import RosProcess
    from cyborg.msgs.cyborg_controller import (
        StateMachineAction,
        StateMachineResult,
    )
    from cyborg.msgs.std_msgs import String
    from tests.peer_echo import serve_echo

    process = RosProcess("cyborg_peer", sim_time=True if "--sim-time" in flags else None)
    node = process.node
    serve_echo(node)

    async def execute(goal: object) -> StateMachineResult:
        seconds = float(goal.goal.event or 0)  # type: ignore[attr-defined]
        await asyncio.sleep(seconds)
        return StateMachineResult("succeeded", f"after {seconds}")

    node.action_server("/peer/act", StateMachineAction, execute)
    ticks = node.publisher("/peer/tick", String)
    node.every(1.0, lambda: ticks.publish(String(repr(node.now()))))
    print("READY", flush=True)
    process.run_forever()


def stock_server() -> None:
    import actionlib
    import rospy
    from cyborg_controller.msg import StateMachineAction, StateMachineResult

    rospy.init_node("stock_peer")
    server: actionlib.SimpleActionServer

    def execute(goal: object) -> None:
        seconds = float(goal.event or 0)  # type: ignore[attr-defined]
        preempted = threading.Event()
        server.register_preempt_callback(preempted.set)
        if preempted.wait(seconds) or server.is_preempt_requested():
            server.set_preempted(StateMachineResult("preempted", ""))
        else:
            server.set_succeeded(StateMachineResult("succeeded", f"after {seconds}"))

    server = actionlib.SimpleActionServer("/stock/act", StateMachineAction, execute, False)
    server.start()
    print("READY", flush=True)
    rospy.spin()


def stock_client(action: str, seconds: str = "0.05") -> None:
    import actionlib
    import rospy
    from cyborg_controller.msg import StateMachineAction, StateMachineGoal

    rospy.init_node("stock_client_peer")
    client = actionlib.SimpleActionClient(action, StateMachineAction)
    if not client.wait_for_server(rospy.Duration(10)):
        print("RESULT no-server", flush=True)
        return
    client.send_goal(StateMachineGoal("idle", seconds, "test", "EXECUTE"))
    print("SENT", flush=True)
    finished = client.wait_for_result(rospy.Duration(max(10.0, 2 * float(seconds))))
    result = client.get_result()
    print(
        "RESULT",
        client.get_state() if finished else "timeout",
        getattr(result, "status", ""),
        getattr(result, "message", ""),
        flush=True,
    )


def forgetful() -> None:
    import time

    import rospy
    from actionlib_msgs.msg import GoalID, GoalStatus, GoalStatusArray
    from cyborg_controller.msg import (
        StateMachineActionFeedback,
        StateMachineActionGoal,
        StateMachineActionResult,
    )

    rospy.init_node("forgetful_peer")
    goals: dict[str, tuple[object, float, float]] = {}  # id -> (GoalID, received, listed for)
    lock = threading.Lock()

    def on_goal(msg: StateMachineActionGoal) -> None:
        with lock:
            goals[msg.goal_id.id] = (msg.goal_id, time.monotonic(), float(msg.goal.event or 0))

    status = rospy.Publisher("/forgetful/act/status", GoalStatusArray, queue_size=10)
    result = rospy.Publisher("/forgetful/act/result", StateMachineActionResult, queue_size=10)
    feedback = rospy.Publisher("/forgetful/act/feedback", StateMachineActionFeedback, queue_size=1)
    rospy.Subscriber("/forgetful/act/goal", StateMachineActionGoal, on_goal)
    rospy.Subscriber("/forgetful/act/cancel", GoalID, lambda msg: None)
    print("READY", flush=True)
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        now = time.monotonic()
        with lock:
            listed = [
                GoalStatus(goal_id=goal_id, status=GoalStatus.ACTIVE, text="working")
                for goal_id, received, listed_for in goals.values()
                if now - received < listed_for
            ]
        status.publish(GoalStatusArray(status_list=listed))
        rate.sleep()
    del result, feedback


def thesis_module(node: str, action: str, line: str) -> None:
    import actionlib
    import rospy
    from cyborg_controller.msg import StateMachineAction, StateMachineResult
    from std_msgs.msg import String

    rospy.init_node(node)
    say = rospy.Publisher("/cyborg_text_to_speech/text_to_speech", String, queue_size=10)
    server: actionlib.SimpleActionServer

    def execute(goal: object) -> None:
        say.publish(String(line))
        for _ in range(10):
            if server.is_preempt_requested():
                server.set_preempted()
                return
            rospy.sleep(0.1)
        server.set_succeeded(StateMachineResult("succeeded", line))

    server = actionlib.SimpleActionServer(action, StateMachineAction, execute, False)
    server.start()
    print("READY", flush=True)
    rospy.spin()


if __name__ == "__main__":
    kind, *rest = sys.argv[1:]
    kinds = {
        "echo": echo,
        "stock_server": stock_server,
        "stock_client": stock_client,
        "forgetful": forgetful,
        "thesis_module": thesis_module,
    }
    kinds[kind](*rest)
