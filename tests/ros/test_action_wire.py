"""Our actionlib server and client seen on the wire: a plain rospy peer in this process
sends goals and cancels with ids and stamps of its choosing and reads every status,
feedback and result message, against a real rosmaster."""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import Iterator
from typing import Any

import pytest

from cyborg.middleware.ros1 import actions as ros_actions
from cyborg.middleware.ros1.convert import from_ros, ros_action_classes, to_ros
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.base import MessageError
from cyborg.msgs.cyborg_controller import (
    StateMachineAction,
    StateMachineFeedback,
    StateMachineGoal,
    StateMachineResult,
)

pytestmark = pytest.mark.ros

S = GoalStatus


class Wire:
    """A plain rospy action client on `name`: what it sends is raw, what it hears is kept."""

    def __init__(self, ros: Any, name: str) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID, GoalStatusArray

        self.ros = ros
        self.name = name
        goal_cls, result_cls, feedback_cls = ros_action_classes(StateMachineAction)
        self._goal_cls = goal_cls
        self.statuses: list[Any] = []
        self.results: list[Any] = []
        self.feedback: list[Any] = []
        self.goal_pub = rospy.Publisher(f"{name}/goal", goal_cls, queue_size=10)
        self.cancel_pub = rospy.Publisher(f"{name}/cancel", GoalID, queue_size=10)
        self.subs = [
            rospy.Subscriber(f"{name}/status", GoalStatusArray, self.statuses.append),
            rospy.Subscriber(f"{name}/result", result_cls, self.results.append),
            rospy.Subscriber(f"{name}/feedback", feedback_cls, self.feedback.append),
        ]
        assert ros.run_until(self.connected, 10.0)

    def connected(self) -> bool:
        return bool(
            self.goal_pub.get_num_connections()
            and self.cancel_pub.get_num_connections()
            and self.statuses
            and all(s.get_num_connections() for s in self.subs)
        )

    def send(self, goal_id: str, event: str = "30", stamp: float | None = None) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID

        when = rospy.Time.from_sec(stamp) if stamp is not None else rospy.Time(0)
        self.goal_pub.publish(
            self._goal_cls(
                goal_id=GoalID(stamp=when, id=goal_id),
                goal=to_ros(StateMachineGoal("a", event, "b")),
            )
        )

    def cancel(self, goal_id: str = "", stamp: float = 0.0) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID

        self.cancel_pub.publish(GoalID(stamp=rospy.Time.from_sec(stamp), id=goal_id))

    def result_of(self, goal_id: str, timeout: float = 10.0) -> Any:
        def found() -> bool:
            return any(r.status.goal_id.id == goal_id for r in self.results)

        assert self.ros.run_until(found, timeout), f"no result for {goal_id}"
        return next(r for r in self.results if r.status.goal_id.id == goal_id)

    def listed(self, goal_id: str) -> list[tuple[int, str]]:
        """(status, text) of `goal_id` in the last status list."""
        last = self.statuses[-1].status_list if self.statuses else []
        return [(s.status, s.text) for s in last if s.goal_id.id == goal_id]

    def wait_listed(self, goal_id: str, status: GoalStatus, timeout: float = 10.0) -> bool:
        return self.ros.run_until(
            lambda: any(st == int(status) for st, _ in self.listed(goal_id)), timeout
        )

    def close(self) -> None:
        for sub in self.subs:
            sub.unregister()
        self.goal_pub.unregister()
        self.cancel_pub.unregister()


async def sleepy(goal: Any) -> StateMachineResult:
    """Runs for `goal.event` seconds, with one feedback first."""
    goal.publish_feedback(StateMachineFeedback("working", goal.goal.previous_state))
    await asyncio.sleep(float(goal.goal.event))
    return StateMachineResult("succeeded", goal.goal.current_state)


@pytest.fixture
def served(ros: Any, request: pytest.FixtureRequest) -> Any:
    name = f"/wire_{request.node.name[5:40]}"
    server = ros.node.action_server(name, StateMachineAction, sleepy)
    wire = Wire(ros, name)
    yield server, wire
    wire.close()
    server.close()
    ros.run_for(0.2)


def test_a_goal_runs_with_feedback_and_its_result_on_the_wire(served: Any, ros: Any) -> None:
    server, wire = served
    wire.send("g1", "0.2", stamp=5.0)
    assert wire.wait_listed("g1", S.ACTIVE)
    assert server.active_goal is not None and server.active_goal.sender == "/cyborg_test"
    result = wire.result_of("g1")
    assert (result.status.status, result.status.text) == (int(S.SUCCEEDED), "")
    assert (result.result.status, result.result.message) == ("succeeded", "b")
    assert server._ros_ids == {}  # a finished goal is forgotten (its id stays listed a while)
    assert result.status.goal_id.stamp.to_sec() == 5.0
    # feedback and result travel on two connections: either may come in first
    assert ros.run_until(lambda: any(f.status.goal_id.id == "g1" for f in wire.feedback), 10.0)
    [feedback] = [f for f in wire.feedback if f.status.goal_id.id == "g1"]
    assert (feedback.feedback.status, feedback.feedback.message) == ("working", "a")
    assert feedback.status.status == int(S.ACTIVE)
    assert result.header.stamp.to_sec() > 0 and feedback.header.stamp.to_sec() > 0
    assert wire.wait_listed("g1", S.SUCCEEDED)  # finished goals stay listed
    assert wire.listed("g1") == [(int(S.SUCCEEDED), "")]


def test_a_finished_goal_leaves_the_status_list_after_finished_kept(
    served: Any, ros: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(ros_actions, "FINISHED_KEPT", 1.0)
    _, wire = served
    wire.send("g1", "0")
    wire.result_of("g1")
    assert wire.wait_listed("g1", S.SUCCEEDED)  # listed at once, with the result
    assert ros.run_until(lambda: wire.listed("g1") == [], 10.0)


def test_the_status_is_published_as_a_heartbeat(served: Any, ros: Any) -> None:
    _, wire = served
    before = len(wire.statuses)
    # a status every STATUS_PERIOD (0.2 s) with nothing happening
    assert ros.run_until(lambda: len(wire.statuses) - before >= 3, 10.0)
    assert all(m.header.stamp.to_sec() > 0 for m in wire.statuses)


def test_a_goal_without_an_id_or_stamp_is_given_both(served: Any, ros: Any) -> None:
    server, wire = served
    wire.send("", "30")
    assert ros.run_until(lambda: server.active_goal is not None, 10.0)
    goal_id = server.active_goal.reply_to
    assert goal_id.id.startswith("/cyborg_test-") and goal_id.stamp.to_sec() > 0
    assert wire.wait_listed(goal_id.id, S.ACTIVE)


def test_a_goal_sent_twice_runs_once(served: Any, ros: Any) -> None:
    server, wire = served
    wire.send("g1", "0.3")
    wire.send("g1", "0.3")
    wire.result_of("g1")
    ros.run_for(0.3)
    assert [r.status.goal_id.id for r in wire.results] == ["g1"]
    wire.send("g1", "0")  # finished and known: still not run again
    ros.run_for(0.3)
    assert len(wire.results) == 1 and server.active_goal is None


def test_cancel_by_id_preempts_the_goal_and_only_it(served: Any, ros: Any) -> None:
    _, wire = served
    wire.send("g1", "30")
    assert wire.wait_listed("g1", S.ACTIVE)
    wire.cancel("other")
    ros.run_for(0.2)
    assert wire.listed("g1")[0][0] == int(S.ACTIVE)
    wire.cancel("g1")
    result = wire.result_of("g1")
    assert (result.status.status, result.status.text) == (int(S.PREEMPTED), "cancel requested")


def test_cancel_all_preempts_whatever_runs(served: Any, ros: Any) -> None:
    _, wire = served
    wire.send("g1", "30", stamp=100.0)
    assert wire.wait_listed("g1", S.ACTIVE)
    wire.cancel("", 0.0)
    assert wire.result_of("g1").status.status == int(S.PREEMPTED)


def test_cancel_by_stamp_takes_goals_stamped_up_to_it(served: Any, ros: Any) -> None:
    _, wire = served
    wire.send("late", "30", stamp=200.0)
    assert wire.wait_listed("late", S.ACTIVE)
    wire.cancel("", 150.0)  # before the goal's stamp: it stays
    ros.run_for(0.3)
    assert wire.listed("late")[0][0] == int(S.ACTIVE)
    wire.cancel("", 200.0)  # at its stamp: it goes
    assert wire.result_of("late").status.status == int(S.PREEMPTED)


def test_a_goal_stamped_before_an_earlier_cancel_is_cancelled_on_arrival(
    served: Any, ros: Any
) -> None:
    _, wire = served
    wire.cancel("", 300.0)
    ros.run_for(0.2)
    wire.send("stale", "30", stamp=250.0)
    assert wire.result_of("stale").status.status == int(S.PREEMPTED)
    wire.send("fresh", "0", stamp=350.0)  # stamped after the cancel: it runs
    assert wire.result_of("fresh").status.status == int(S.SUCCEEDED)


def test_a_malformed_goal_is_rejected_and_logged(
    served: Any, ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    from actionlib_msgs.msg import GoalID
    from std_msgs.msg import Int32

    server, wire = served
    goal_cls, _, _ = ros_action_classes(StateMachineAction)
    bad = goal_cls(goal_id=GoalID(id="bad"))
    bad.goal = Int32(3)  # what a peer with another definition could hand over
    with caplog.at_level(logging.WARNING):
        server._receive_goal(bad, "/odd_peer")
        result = wire.result_of("bad")
    assert result.status.status == int(S.REJECTED)
    [line] = [m for m in caplog.messages if "malformed goal" in m]
    with pytest.raises(MessageError) as why:
        from_ros(Int32(3), StateMachineGoal)
    assert line == f"{wire.name}: malformed goal from /odd_peer: {why.value}"


def test_closing_aborts_the_running_goal_on_the_wire_then_takes_no_more(
    ros: Any,
) -> None:
    server = ros.node.action_server("/wire_closing", StateMachineAction, sleepy)
    wire = Wire(ros, "/wire_closing")
    try:
        wire.send("g1", "30")
        assert wire.wait_listed("g1", S.ACTIVE)
        server.close()
        server.close()  # twice is fine
        result = wire.result_of("g1")
        assert (result.status.status, result.status.text) == (
            int(S.ABORTED),
            "server shutting down",
        )
        assert ros.run_until(lambda: not wire.subs[0].get_num_connections(), 10.0)
        assert server.active_goal is None
    finally:
        wire.close()


def test_a_new_subscriber_hears_the_status_at_once(
    ros: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(ros_actions, "STATUS_PERIOD", 1000.0)  # no heartbeat to wait for
    server = ros.node.action_server("/wire_at_once", StateMachineAction, sleepy)
    try:
        ros.run_for(0.3)  # the status published at start went to nobody
        wire = Wire(ros, "/wire_at_once")  # waits for a first status
        wire.close()
    finally:
        server.close()


# -- our client against our server, and the messages it must survive ----------------


def test_our_client_follows_a_goal_with_feedback_to_its_result(ros: Any) -> None:
    release = asyncio.Event()

    async def gated(goal: Any) -> StateMachineResult:
        goal.publish_feedback(StateMachineFeedback("working", goal.goal.previous_state))
        await release.wait()  # the result waits until the test has seen the feedback
        return StateMachineResult("succeeded", goal.goal.current_state)

    server = ros.node.action_server("/wire_pair", StateMachineAction, gated)
    client = ros.node.action_client("/wire_pair", StateMachineAction)
    fed: list[Any] = []
    try:
        assert ros.run(client.wait_for_server(10.0))
        goal = client.send_goal(
            StateMachineGoal("x", "0.2", "y"), on_feedback=lambda g, f: fed.append(f)
        )
        assert ros.run_until(lambda: bool(fed), 10.0)
        release.set()
        assert ros.run(goal.wait_done(10.0))
        assert (goal.status, goal.result) == (S.SUCCEEDED, StateMachineResult("succeeded", "y"))
        assert goal.was_active and fed == [StateMachineFeedback("working", "x")]
        assert client.server_available
    finally:
        client.close()
        server.close()
    assert ros.run_until(lambda: not client.server_available, 5.0)


def test_a_client_sees_its_server_go_once_the_status_stops(ros: Any) -> None:
    server = ros.node.action_server("/wire_going", StateMachineAction, sleepy)
    client = ros.node.action_client("/wire_going", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        server.close()
        # the topics went away: no status and no connection any more
        assert ros.run_until(lambda: not client.server_available, 10.0)
        goal = client.send_goal(StateMachineGoal())
        assert ros.run(goal.wait_done(2.0)) and goal.status is S.LOST
    finally:
        client.close()


class Raw:
    """A status, result or feedback message as rospy would hand it over."""

    def __init__(self, goal_id: str, status: int, text: str = "", **fields: Any) -> None:
        from actionlib_msgs.msg import GoalID
        from actionlib_msgs.msg import GoalStatus as RosGoalStatus

        self.status = RosGoalStatus(goal_id=GoalID(id=goal_id), status=status, text=text)
        for key, value in fields.items():
            setattr(self, key, value)


@contextlib.contextmanager
def started_goal(ros: Any, name: str) -> Iterator[tuple[Any, Any]]:
    """Our client with a goal running on our server, both closed afterwards."""
    server = ros.node.action_server(name, StateMachineAction, sleepy)
    client = ros.node.action_client(name, StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        goal = client.send_goal(StateMachineGoal("a", "30", "b"))
        assert ros.run(goal.wait_active(10.0))
        yield client, goal
    finally:
        client.close()
        server.close()


def test_a_malformed_result_aborts_the_goal(ros: Any, caplog: pytest.LogCaptureFixture) -> None:
    from std_msgs.msg import Int32

    with started_goal(ros, "/wire_bad_result") as (client, goal):
        with caplog.at_level(logging.WARNING):
            client._receive_result(Raw(goal.goal_id, int(S.SUCCEEDED), result=Int32(1)))
        with pytest.raises(MessageError) as why:
            from_ros(Int32(1), StateMachineResult)
        assert (goal.status, goal.status_text) == (S.ABORTED, f"malformed result: {why.value}")
        assert f"/wire_bad_result: malformed result: {why.value}" in caplog.messages
        assert goal.goal_id not in client.goals


def test_a_result_with_a_status_that_is_not_final_ends_the_goal_aborted(ros: Any) -> None:
    from cyborg.middleware.ros1.convert import to_ros as convert

    with started_goal(ros, "/wire_not_final") as (client, goal):
        result = convert(StateMachineResult("odd", "x"))
        client._receive_result(Raw(goal.goal_id, int(S.ACTIVE), "still", result=result))
        assert (goal.status, goal.status_text) == (S.ABORTED, "still")
        assert goal.result == StateMachineResult("odd", "x")


def test_a_result_for_an_unknown_goal_is_ignored(ros: Any) -> None:
    with started_goal(ros, "/wire_unknown_result") as (client, goal):
        client._receive_result(Raw("nobody", int(S.SUCCEEDED)))
        assert goal.status is S.ACTIVE


def test_an_unknown_status_value_is_logged_and_the_goal_goes_on(
    ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    from actionlib_msgs.msg import GoalStatusArray

    with started_goal(ros, "/wire_odd_status") as (client, goal):
        msg = GoalStatusArray(status_list=[Raw(goal.goal_id, 42).status])
        with caplog.at_level(logging.WARNING):
            client._receive_status(msg)
        assert "/wire_odd_status: unknown goal status 42" in caplog.messages
        assert goal.status is S.ACTIVE


def test_malformed_feedback_is_logged_and_dropped(
    ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    from std_msgs.msg import Int32

    with started_goal(ros, "/wire_bad_feedback") as (client, goal):
        before = goal.feedback
        with caplog.at_level(logging.WARNING):
            client._receive_feedback(Raw(goal.goal_id, int(S.ACTIVE), feedback=Int32(1)))
            client._receive_feedback(Raw("nobody", int(S.ACTIVE), feedback=Int32(1)))
        assert goal.feedback == before
        lines = [m for m in caplog.messages if "malformed feedback" in m]
        with pytest.raises(MessageError) as why:
            from_ros(Int32(1), StateMachineFeedback)
        assert lines == [f"/wire_bad_feedback: malformed feedback: {why.value}"]


def test_the_action_topics_use_the_options_the_adapter_promises(ros: Any) -> None:
    server = ros.node.action_server("/wire_options", StateMachineAction, sleepy)
    client = ros.node.action_client("/wire_options", StateMachineAction)
    try:
        # the small, rare action messages are written in the caller's thread ...
        for pub in (server._status_pub, server._result_pub, client._goal_pub, client._cancel_pub):
            assert pub.impl.queue_size is None
        assert server._feedback_pub.impl.queue_size == 100  # ... feedback through a queue
        # and every subscriber asks for TCP_NODELAY, with rospy queues that hold a burst
        for sub in (server._goal_sub, server._cancel_sub, *client._subs):
            assert sub.impl.tcp_nodelay is True
        queues = [s.impl.queue_size for s in (server._goal_sub, server._cancel_sub, *client._subs)]
        assert queues == [100, 100, 10, 100, 100]  # goal, cancel; status, result, feedback
    finally:
        client.close()
        server.close()


def test_feedback_that_cannot_be_converted_is_logged_and_not_sent(
    served: Any, ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    class Elsewhere(StateMachineFeedback):
        _type = "no_such_package/Thing"  # a type ROS has no class for

    server, wire = served
    wire.send("g1", "30")
    # the goal's own first feedback is in before the odd one is tried
    assert ros.run_until(lambda: any(f.status.goal_id.id == "g1" for f in wire.feedback), 10.0)
    before = len(wire.feedback)
    with caplog.at_level(logging.WARNING):
        server.active_goal.publish_feedback(Elsewhere())
        ros.run_for(0.2)
    assert len(wire.feedback) == before
    [line] = [m for m in caplog.messages if "feedback not sent" in m]
    assert line.startswith(f"{wire.name}: feedback not sent: no Python class for ROS type")


def test_a_closed_client_sends_nothing_and_is_never_available(ros: Any) -> None:
    server = ros.node.action_server("/wire_closed_client", StateMachineAction, sleepy)
    wire_cancels: list[Any] = []
    import rospy
    from actionlib_msgs.msg import GoalID

    listener = rospy.Subscriber("/wire_closed_client/cancel", GoalID, wire_cancels.append)
    client = ros.node.action_client("/wire_closed_client", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        goal = client.send_goal(StateMachineGoal("a", "30", "b"))
        assert ros.run(goal.wait_active(10.0))
        client.close()
        client.close()  # twice is fine
        assert not client.server_available
        client.cancel_all()
        goal.cancel()
        ros.run_for(0.3)
        assert wire_cancels == []
        late = client.send_goal(StateMachineGoal())
        assert ros.run(late.wait_done(2.0)) and late.status is S.LOST
    finally:
        listener.unregister()
        server.close()


def test_cancel_all_is_stamped_and_spares_later_goals(ros: Any) -> None:
    import rospy
    from actionlib_msgs.msg import GoalID

    server = ros.node.action_server("/wire_cancel_all", StateMachineAction, sleepy)
    heard: list[Any] = []
    listener = rospy.Subscriber("/wire_cancel_all/cancel", GoalID, heard.append)
    client = ros.node.action_client("/wire_cancel_all", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        assert ros.run_until(lambda: listener.get_num_connections() > 0, 10.0)
        first = client.send_goal(StateMachineGoal("a", "30", "b"))
        assert ros.run(first.wait_active(10.0))
        client.cancel_all()
        assert ros.run(first.wait_done(10.0)) and first.status is S.PREEMPTED
        assert ros.run_until(lambda: bool(heard), 5.0)
        assert heard[0].id == "" and heard[0].stamp.to_sec() > 0  # "everything before now"
        second = client.send_goal(StateMachineGoal("a", "0.1", "b"))
        assert ros.run(second.wait_done(10.0)) and second.status is S.SUCCEEDED
    finally:
        listener.unregister()
        client.close()
        server.close()


def test_a_goal_after_a_cancel_all_on_a_held_clock_is_not_canceled(
    ros: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A simulated clock held at its start (as `scenario --ros` starts it): the goal sent
    after a cancel-all has the cancel's very time; it must not be taken as covered by it."""
    import rospy
    from actionlib_msgs.msg import GoalID

    server = ros.node.action_server("/wire_held_clock", StateMachineAction, sleepy)
    heard: list[Any] = []
    listener = rospy.Subscriber("/wire_held_clock/cancel", GoalID, heard.append)
    client = ros.node.action_client("/wire_held_clock", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        assert ros.run_until(lambda: listener.get_num_connections() > 0, 10.0)
        held = rospy.Time(1797238800, 0)
        monkeypatch.setattr(rospy, "get_rostime", lambda: held)
        monkeypatch.setattr(rospy.Time, "now", staticmethod(lambda: held))
        client.cancel_all()
        assert ros.run_until(lambda: bool(heard), 5.0) and heard[0].stamp == held
        goal = client.send_goal(StateMachineGoal("a", "0.1", "b"))
        assert ros.run(goal.wait_done(10.0)) and goal.status is S.SUCCEEDED, goal.status_text
    finally:
        listener.unregister()
        client.close()
        server.close()


def test_a_status_from_the_server_keeps_its_goals_acknowledged(ros: Any) -> None:
    with started_goal(ros, "/wire_acknowledged") as (client, goal):
        seen = client._acknowledged.get(goal.goal_id)
        assert seen is not None and client._last_status is not None
        assert ros.run_until(lambda: client._acknowledged[goal.goal_id] > seen, 10.0)
        assert goal.status is S.ACTIVE


@pytest.mark.parametrize("stamp", [0.25, 300.0])
def test_a_goal_stamped_at_or_before_a_cancel_is_cancelled_also_near_zero_time(
    served: Any, ros: Any, stamp: float
) -> None:
    """Simulated time starts at 0: stamps under a second are real stamps too."""
    _, wire = served
    wire.send("early", "30", stamp=stamp)
    assert wire.wait_listed("early", S.ACTIVE)
    wire.cancel("", stamp)  # "everything stamped up to here"
    assert wire.result_of("early").status.status == int(S.PREEMPTED)
    wire.send("same", "30", stamp=stamp)  # arriving after, stamped exactly at the cancel
    assert wire.result_of("same").status.status == int(S.PREEMPTED)


def test_a_client_cancels_one_goal_by_its_id_alone(ros: Any) -> None:
    import rospy
    from actionlib_msgs.msg import GoalID

    heard: list[Any] = []
    listener = rospy.Subscriber("/wire_cancel_one/cancel", GoalID, heard.append)
    try:
        with started_goal(ros, "/wire_cancel_one") as (_client, goal):
            assert ros.run_until(lambda: listener.get_num_connections() > 0, 10.0)
            goal.cancel()
            assert ros.run(goal.wait_done(10.0)) and goal.status is S.PREEMPTED
            assert ros.run_until(lambda: bool(heard), 5.0)
            [cancel] = heard
            assert (cancel.id, cancel.stamp.to_sec()) == (goal.goal_id, 0.0)  # not by stamp
    finally:
        listener.unregister()


def test_an_execute_that_fails_aborts_its_goal_and_is_logged_with_the_action(
    ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    async def broken(goal: Any) -> StateMachineResult:
        raise RuntimeError("no hardware")

    server = ros.node.action_server("/wire_broken", StateMachineAction, broken)
    wire = Wire(ros, "/wire_broken")
    try:
        with caplog.at_level(logging.ERROR):
            wire.send("g1", "0")
            result = wire.result_of("g1")
        assert (result.status.status, result.status.text) == (
            int(S.ABORTED),
            "exception in execute: RuntimeError('no hardware')",
        )
        assert "/wire_broken: execute failed: RuntimeError('no hardware')" in caplog.messages
    finally:
        wire.close()
        server.close()


def test_a_cooperative_server_ends_a_cancelled_goal_itself_with_its_result(ros: Any) -> None:
    async def cooperative(goal: Any) -> StateMachineResult:
        await goal.cancel_requested.wait()
        return StateMachineResult("stopped", "tidied up")

    server = ros.node.action_server(
        "/wire_cooperative", StateMachineAction, cooperative, cancel_by_task=False
    )
    wire = Wire(ros, "/wire_cooperative")
    try:
        wire.send("g1", "30")
        assert wire.wait_listed("g1", S.ACTIVE)
        wire.cancel("g1")
        result = wire.result_of("g1")
        assert result.status.status == int(S.PREEMPTED)
        assert (result.result.status, result.result.message) == ("stopped", "tidied up")
    finally:
        wire.close()
        server.close()


def test_a_status_that_cannot_be_published_is_noted_in_the_debug_log(
    served: Any, ros: Any, caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    server, wire = served

    def refuse(msg: Any) -> None:
        raise OSError("rospy is shutting down")

    monkeypatch.setattr(server._status_pub, "publish", refuse)
    with caplog.at_level(logging.DEBUG):
        server._publish_status()
    assert (
        f"{wire.name}: status not published: OSError('rospy is shutting down')" in caplog.messages
    )


def test_our_client_stamps_its_goals_and_forgets_them_once_done(ros: Any) -> None:
    import rospy

    goal_cls, _, _ = ros_action_classes(StateMachineAction)
    sent: list[Any] = []
    listener = rospy.Subscriber("/wire_stamped/goal", goal_cls, sent.append)
    statuses: list[str] = []
    server = ros.node.action_server("/wire_stamped", StateMachineAction, sleepy)
    client = ros.node.action_client("/wire_stamped", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        assert ros.run_until(lambda: listener.get_num_connections() > 0, 10.0)
        goal = client.send_goal(
            StateMachineGoal("a", "0.1", "b"), on_status=lambda g: statuses.append(g.status.name)
        )
        assert ros.run(goal.wait_done(10.0)) and goal.status is S.SUCCEEDED
        assert ros.run_until(lambda: bool(sent), 5.0)
        [wire_goal] = sent
        stamp = wire_goal.goal_id.stamp.to_sec()
        assert wire_goal.goal_id.id == goal.goal_id and stamp > 0  # "cancel all before" works
        assert wire_goal.header.stamp.to_sec() == stamp
        assert statuses[0] == "ACTIVE" and statuses[-1] == "SUCCEEDED"
        assert goal.goal_id not in client._acknowledged  # nothing kept of a finished goal
    finally:
        listener.unregister()
        client.close()
        server.close()


def test_a_goal_longer_than_the_status_timeout_stays_with_a_live_server(ros: Any) -> None:
    with started_goal(ros, "/wire_long") as (client, goal):
        ros.run_for(ros_actions.STATUS_TIMEOUT + 0.5)  # heartbeats keep it acknowledged
        assert goal.status is S.ACTIVE
        assert client.server_available


def test_the_servers_status_text_reaches_the_client(ros: Any) -> None:
    release = asyncio.Event()

    async def cooperative(goal: Any) -> StateMachineResult:
        await goal.cancel_requested.wait()
        await release.wait()
        return StateMachineResult("stopped", "")

    server = ros.node.action_server(
        "/wire_text", StateMachineAction, cooperative, cancel_by_task=False
    )
    client = ros.node.action_client("/wire_text", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(10.0))
        goal = client.send_goal(StateMachineGoal())
        assert ros.run(goal.wait_active(10.0))
        goal.cancel()
        assert ros.run_until(lambda: goal.status is S.PREEMPTING, 10.0)
        assert goal.status_text == "cancel requested"
        release.set()
        assert ros.run(goal.wait_done(10.0)) and goal.status is S.PREEMPTED
    finally:
        client.close()
        server.close()
