"""The node API on a real rosmaster: topics, parameters, services and actions,
within this process and across processes, and interoperation with stock actionlib."""

from __future__ import annotations

import asyncio
import os
import re
import signal
import time
from typing import Any

import pytest

from cyborg.middleware.ros1.actions import STATUS_TIMEOUT
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.cyborg_controller import (
    EmotionalStateService,
    StateMachineAction,
    StateMachineGoal,
    StateMachineResult,
)
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo, ServiceError, ServiceUnavailable

pytestmark = pytest.mark.ros


def wait_ready(peer: Any, timeout: float = 15.0) -> None:
    deadline = time.monotonic() + timeout
    while "READY" not in peer.output():
        assert peer.proc.poll() is None, peer.output()
        assert time.monotonic() < deadline, f"peer not ready: {peer.output()}"
        time.sleep(0.05)


def test_publisher_identity_and_latching(ros: Any) -> None:
    node = ros.node
    pub = node.publisher("/latched_topic", String, latch=True)
    before = node.clock.now()
    pub.publish(String("first"))
    pub.publish(String("last"))
    got: list[tuple[String, MessageInfo]] = []
    sub = node.subscribe("/latched_topic", String, lambda m, i: got.append((m, i)))
    try:
        assert ros.run_until(lambda: bool(got), 5.0)
        ros.run_for(0.1)
        assert [m.data for m, _ in got] == ["last"]
        assert got[0][1].sender == "/cyborg_test"
        assert got[0][1].topic == "/latched_topic"
        assert before <= got[0][1].stamp <= node.clock.now()  # received on the node's clock
    finally:
        sub.close()
        pub.close()


def test_a_slow_subscriber_keeps_exactly_its_queue_size(
    ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level("WARNING")
    node = ros.node
    got: list[str] = []
    sub = node.subscribe("/burst", String, lambda m, i: got.append(m.data), queue_size=5)
    pub = node.publisher("/burst", String)
    try:
        assert ros.run_until(lambda: pub.subscriber_count() > 0, 5.0)
        for i in range(200):
            pub.publish(String(str(i)))
        # the loop is not running: messages pile up on our side of the subscription until
        # the last one is in (waited for on the queue itself, not for a fixed time)
        deadline = time.monotonic() + 30.0
        while not (sub._queue.items and sub._queue.items[-1][0].data == "199"):
            assert time.monotonic() < deadline, "the burst did not arrive"
            time.sleep(0.01)
        ros.run_for(0.1)
        assert got == [str(i) for i in range(195, 200)]  # the newest 5, in order
        assert sub.dropped > 0  # the older ones were dropped on our side, and counted
        assert "/burst: subscriber too slow, 1 messages dropped" in caplog.messages
    finally:
        sub.close()
        pub.close()


def test_parameters_live_on_the_parameter_server(ros: Any) -> None:
    import rospy

    node = ros.node
    node.set_param("/state_resources", {"speaker": ["cyborg_music"]})
    assert rospy.get_param("/state_resources") == {"speaker": ["cyborg_music"]}
    assert node.get_param("/state_resources") == {"speaker": ["cyborg_music"]}
    node.delete_param("/state_resources")
    node.delete_param("/state_resources")  # deleting twice is fine
    assert node.get_param("/state_resources", None) is None
    with pytest.raises(KeyError):
        node.get_param("/state_resources")
    node.set_param("~private", 3)
    assert rospy.get_param("/cyborg_test/private") == 3


def test_topics_and_services_across_processes(ros: Any, peers: Any) -> None:
    node = ros.node
    wait_ready(peers.start("echo"))
    got: list[tuple[String, MessageInfo]] = []
    node.subscribe("/peer/out", String, lambda m, i: got.append((m, i)))
    pub = node.publisher("/peer/in", String)
    assert ros.run_until(lambda: pub.subscriber_count() > 0, 10.0)

    async def ping() -> None:
        while not got:
            pub.publish(String("ping"))
            await asyncio.sleep(0.1)

    ros.run(asyncio.wait_for(ping(), 10.0))
    assert got[0][0].data == "/cyborg_test|ping"
    assert got[0][1].sender == "/cyborg_peer"

    request = EmotionalStateService.Request
    answer = ros.run(node.call("/peer/srv", EmotionalStateService, request("x")))
    assert answer.emotional_state == "echo:x"
    assert answer.current_arousal == -0.5
    with pytest.raises(ServiceError, match="failed"):
        ros.run(node.call("/peer/srv", EmotionalStateService, request("fail")))
    started = time.monotonic()
    with pytest.raises(ServiceUnavailable):
        ros.run(node.call("/no/such", EmotionalStateService, request(), 0.3))
    assert time.monotonic() - started < 3.0


def test_actions_succeed_preempt_and_are_lost_with_their_server(ros: Any, peers: Any) -> None:
    node = ros.node
    peer = peers.start("echo")
    wait_ready(peer)
    client = node.action_client("/peer/act", StateMachineAction)
    assert ros.run(client.wait_for_server(10.0))

    done = client.send_goal(StateMachineGoal("a", "0.05", "b"))
    assert ros.run(done.wait_done(5.0))
    assert done.status is GoalStatus.SUCCEEDED
    assert done.result == StateMachineResult("succeeded", "after 0.05")
    assert done.was_active

    long = client.send_goal(StateMachineGoal("a", "30", "b"))
    assert ros.run(long.wait_active(5.0))
    long.cancel()
    assert ros.run(long.wait_done(5.0))
    assert long.status is GoalStatus.PREEMPTED

    running = client.send_goal(StateMachineGoal("a", "30", "b"))
    assert ros.run(running.wait_active(5.0))
    peer.stop()  # SIGTERM: the server aborts its goal on the way out
    assert ros.run(running.wait_done(10.0))
    assert (running.status, running.status_text) == (GoalStatus.ABORTED, "server shutting down")

    peer = peers.start("echo")
    wait_ready(peer)
    assert ros.run(client.wait_for_server(10.0))
    orphan = client.send_goal(StateMachineGoal("a", "30", "b"))
    assert ros.run(orphan.wait_active(5.0))
    os.killpg(peer.proc.pid, signal.SIGKILL)  # a crash: no goodbye
    started = time.monotonic()
    assert ros.run(orphan.wait_done(10.0))
    assert (orphan.status, orphan.status_text) == (
        GoalStatus.LOST,
        "action server /peer/act: server silent",
    )
    # lost after STATUS_TIMEOUT of silence (the margin is for a loaded machine)
    assert time.monotonic() - started < STATUS_TIMEOUT + 3.0
    assert not client.server_available
    client.close()


def test_a_goal_to_a_missing_server_is_lost_at_once(ros: Any) -> None:
    client = ros.node.action_client("/nobody/here", StateMachineAction)
    assert not ros.run(client.wait_for_server(0.2))
    goal = client.send_goal(StateMachineGoal())
    assert ros.run(goal.wait_done(1.0))
    assert (goal.status, goal.status_text) == (GoalStatus.LOST, "no action server /nobody/here")
    client.close()


def test_our_client_drives_a_stock_simple_action_server(ros: Any, peers: Any) -> None:
    wait_ready(peers.start("stock_server"))
    client = ros.node.action_client("/stock/act", StateMachineAction)
    assert ros.run(client.wait_for_server(10.0))
    done = client.send_goal(StateMachineGoal("a", "0.05", "b"))
    assert ros.run(done.wait_done(5.0))
    assert (done.status, done.result) == (
        GoalStatus.SUCCEEDED,
        StateMachineResult("succeeded", "after 0.05"),
    )
    first = client.send_goal(StateMachineGoal("a", "30", "b"))
    assert ros.run(first.wait_active(5.0))
    first.cancel()
    assert ros.run(first.wait_done(5.0))
    assert first.status is GoalStatus.PREEMPTED
    client.close()


def test_a_stock_simple_action_client_drives_our_server(ros: Any, peers: Any) -> None:
    seen: list[str] = []

    async def execute(goal: Any) -> StateMachineResult:
        seen.append(goal.sender)
        await asyncio.sleep(float(goal.goal.event))
        return StateMachineResult("succeeded", goal.goal.current_state)

    server = ros.node.action_server("/ours/act", StateMachineAction, execute)
    try:
        peer = peers.start("stock_client", "/ours/act")

        def finished() -> bool:  # the whole line: print writes it in pieces
            return re.search(r"RESULT .*\n", peer.output()) is not None

        assert ros.run_until(finished, 20.0), peer.output()
        line = re.search(r"RESULT .*", peer.output())
        assert line is not None
        assert line.group(0).split() == [
            "RESULT",
            str(int(GoalStatus.SUCCEEDED)),
            "succeeded",
            "test",
        ]
        assert seen == ["/stock_client_peer"]
    finally:
        server.close()


def test_cancel_all_before_the_server_is_connected_still_lands(ros: Any, peers: Any) -> None:
    """A restarted controller cancels what its predecessor left running at once, when
    its cancel publisher has no subscriber yet: the cancel must wait for the server,
    not be dropped by ROS."""
    wait_ready(peers.start("echo"))
    predecessor = peers.start("stock_client", "/peer/act", "30")
    assert ros.run_until(lambda: "SENT" in predecessor.output(), 20.0), predecessor.output()
    time.sleep(0.3)  # the leftover goal is running on the server
    client = ros.node.action_client("/peer/act", StateMachineAction)
    try:
        assert not client.server_available  # not connected yet: ROS would drop a publish
        client.cancel_all()
        result_line = lambda: re.search(r"RESULT .*\n", predecessor.output())  # noqa: E731
        assert ros.run_until(lambda: result_line() is not None, 15.0), (
            "the cancel-all was lost: " + predecessor.output()
        )
        line = re.search(r"RESULT .*", predecessor.output())
        # PREEMPTED when the goal was running; RECALLED if, on a slow machine, the goal
        # reached the server after the cancel-all: either way the cancel was not lost
        cancelled = {str(int(GoalStatus.PREEMPTED)), str(int(GoalStatus.RECALLED))}
        assert line is not None and line.group(0).split()[1] in cancelled
        assert ros.run(client.wait_for_server(10.0))
        after = client.send_goal(StateMachineGoal("a", "0.05", "b"))
        assert ros.run(after.wait_done(5.0))
        assert after.status is GoalStatus.SUCCEEDED  # goals sent after the cancel-all stay
    finally:
        client.close()


def test_simulated_time_follows_clock(ros: Any, peers: Any) -> None:
    """The peer's 1 s timer runs on /clock: five ticks for 5.5 simulated seconds, however
    fast or slow the wall clock goes, and none while /clock stands still."""
    import rospy
    from rosgraph_msgs.msg import Clock

    clock = rospy.Publisher("/clock", Clock, queue_size=10, latch=True)
    clock.publish(Clock(clock=rospy.Time.from_sec(1000.0)))
    ticks: list[float] = []
    sub = ros.node.subscribe("/peer/tick", String, lambda m, i: ticks.append(float(m.data)))
    request = EmotionalStateService.Request

    def peer_now() -> float:
        answer = ros.run(ros.node.call("/peer/now", EmotionalStateService, request()))
        return float(answer.emotional_state)

    try:
        wait_ready(peers.start("echo", "--sim-time"))
        # ticks published before our subscription has connected to the peer are lost
        # (the first one, at 1001, went missing so once): connected first
        assert ros.run_until(lambda: sub._sub.get_num_connections() > 0, 30.0)
        assert peer_now() == 1000.0
        stamp = 1000.0
        while stamp < 1005.5:  # 5.5 simulated seconds, in steps
            stamp += 0.25
            clock.publish(Clock(clock=rospy.Time.from_sec(stamp)))
            ros.run_for(0.02)
        # conditions, not wall time: the peer has seen the last stamp, then its ticks are in
        deadline = time.monotonic() + 30.0
        while peer_now() != stamp:
            assert time.monotonic() < deadline, f"the peer's clock is at {peer_now()}"
            clock.publish(Clock(clock=rospy.Time.from_sec(stamp)))  # in case one was lost
            ros.run_for(0.05)
        assert ros.run_until(lambda: len(ticks) >= 5, 30.0), ticks
        assert ticks == sorted(ticks) and all(1001.0 <= t <= stamp for t in ticks), ticks
        ros.run_for(1.5)  # the clock stands still at 1005.5: the next tick is due at 1006
        assert len(ticks) == 5, ticks
    finally:
        sub.close()
        clock.unregister()
        rospy.set_param("/use_sim_time", False)


def test_a_server_that_forgets_a_goal_while_it_keeps_publishing_loses_it(
    ros: Any, peers: Any
) -> None:
    wait_ready(peers.start("forgetful"))
    client = ros.node.action_client("/forgetful/act", StateMachineAction)
    try:
        assert ros.run(client.wait_for_server(20.0))
        never = client.send_goal(StateMachineGoal("a", "0", "b"))  # never listed
        listed = client.send_goal(StateMachineGoal("a", "1.0", "b"))  # listed for 1 s
        assert ros.run(listed.wait_active(10.0))
        assert ros.run(never.wait_done(STATUS_TIMEOUT + 20.0))
        assert ros.run(listed.wait_done(STATUS_TIMEOUT + 20.0))
        for goal in (listed, never):
            assert goal.status is GoalStatus.LOST
            assert goal.status_text == "action server /forgetful/act: server forgot the goal"
            assert goal.goal_id not in client.goals and goal.goal_id not in client._acknowledged
        assert client.server_available  # the server itself is still there
    finally:
        client.close()


def test_the_adapter_asks_rospy_for_queued_publishing_and_tcp_nodelay(ros: Any) -> None:
    pub = ros.node.publisher("/options", String)
    sub = ros.node.subscribe("/options", String, lambda m, i: None)
    try:
        assert pub._pub.impl.queue_size == 100  # publish never waits for a slow subscriber
        assert sub._sub.impl.tcp_nodelay is True  # no delayed-ACK tails
    finally:
        sub.close()
        pub.close()


def test_closing_unregisters_and_a_closed_publisher_refuses_to_publish(ros: Any) -> None:
    from cyborg.msgs.base import MessageError
    from cyborg.msgs.cyborg_controller import EmotionalFeedback

    node = ros.node
    pub = node.publisher("/closing", String)
    sub = node.subscribe("/closing", String, lambda m, i: None)
    assert ros.run_until(lambda: pub.subscriber_count() > 0, 10.0)
    with pytest.raises(MessageError, match=r"^/closing carries std_msgs/String, not Emotional"):
        pub.publish(EmotionalFeedback())  # type: ignore[arg-type]
    sub.close()
    sub.close()  # twice is fine
    assert ros.run_until(lambda: pub.subscriber_count() == 0, 10.0)
    pub.close()
    pub.close()
    with pytest.raises(RuntimeError, match=r"^publisher on /closing is closed$"):
        pub.publish(String("late"))


def test_a_malformed_message_is_dropped_and_logged_with_its_topic(
    ros: Any, caplog: pytest.LogCaptureFixture
) -> None:
    from std_msgs.msg import Int32

    from cyborg.middleware.ros1.convert import from_ros
    from cyborg.msgs.base import MessageError

    with pytest.raises(MessageError) as why:
        from_ros(Int32(5), String)
    got: list[String] = []
    sub = ros.node.subscribe("/malformed", String, lambda m, i: got.append(m))
    try:
        with caplog.at_level("WARNING"):
            sub._on_ros(Int32(5))  # what rospy's thread would hand over
            ros.run_for(0.1)
        assert got == []
        assert f"/malformed: dropped a malformed message: {why.value}" in caplog.messages
    finally:
        sub.close()


def test_the_sender_is_the_connection_headers_callerid() -> None:
    from cyborg.middleware.ros1.topics import sender_of

    class Received:
        _connection_header = {"callerid": "/talker", "type": "std_msgs/String"}

    class NoCaller:
        _connection_header = {"type": "std_msgs/String"}

    assert sender_of(Received()) == "/talker"
    assert sender_of(NoCaller()) == ""
    assert sender_of(object()) == ""  # made here, not received: no header at all
