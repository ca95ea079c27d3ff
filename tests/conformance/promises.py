"""The node API's promises, written once over the node API and run on every adapter.

Each promise is a function of a running process (`run`, `run_for`, `run_until`) and one
of its nodes; it raises AssertionError when the adapter breaks the promise. Embedded
runs them in the test's process (tests/middleware), ROS 1 against the suite's rosmaster
(tests/ros), ROS 2 in a ROS 2 interpreter in a private network namespace (tests/ros2,
through `run_promises.py`). A difference a middleware forces is listed in `EXCEPTIONS`
with its reason, not papered over in a promise.

Names are under `/conformance/` and carry the promise's name, so promises run one
after another in one process do not hear each other.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import Any, Protocol

from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.cyborg_controller import (
    EmotionalStateService,
    EmotionalStateServiceRequest,
    EmotionalStateServiceResponse,
    StateMachineAction,
    StateMachineGoal,
    StateMachineResult,
)
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo, Node, ServiceUnavailable

WAIT = 10.0
"""Seconds a promise waits for what it expects (discovery on ROS 2 takes the most)."""


class Process(Protocol):
    """What a promise needs of a process (every adapter's LoopProcess and the embedded
    system have it)."""

    def run(self, coro: Any) -> Any: ...
    def run_for(self, seconds: float) -> None: ...
    def run_until(
        self, predicate: Callable[[], bool], timeout: float, poll: float = ...
    ) -> bool: ...


def _heard(node: Node, topic: str, **options: Any) -> tuple[list[tuple[str, MessageInfo]], Any]:
    got: list[tuple[str, MessageInfo]] = []
    sub = node.subscribe(topic, String, lambda m, i: got.append((m.data, i)), **options)
    return got, sub


def latched_topic_reaches_a_late_subscriber(process: Process, node: Node) -> None:
    """A module's own latched topic hands its last message to a subscriber that comes
    later and asks for it, as the controller's latched topics do."""
    pub = node.publisher("/conformance/latched/status", String, latch=True)
    pub.publish(String("first"))
    pub.publish(String("last"))
    process.run_for(0.2)
    got, sub = _heard(node, "/conformance/latched/status", latched=True)
    assert process.run_until(lambda: bool(got), WAIT), "the late subscriber got nothing"
    process.run_for(0.3)
    assert [text for text, _ in got] == ["last"], got
    sub.close()
    pub.close()


def messages_of_one_sender_arrive_in_order(process: Process, node: Node) -> None:
    """What one publisher sends, a subscriber gets, all of it and in order, with the
    sender's node name and the topic."""
    got, sub = _heard(node, "/conformance/order/words")
    pub = node.publisher("/conformance/order/words", String)
    assert process.run_until(lambda: pub.subscriber_count() >= 1, WAIT), "no match"
    sent = [f"word {n}" for n in range(50)]
    for text in sent:
        pub.publish(String(text))
    assert process.run_until(lambda: len(got) >= len(sent), WAIT), len(got)
    assert [text for text, _ in got] == sent
    info = got[0][1]
    assert (info.sender, info.topic) == (node.name, "/conformance/order/words"), info
    sub.close()
    pub.close()


def _burst(process: Process, node: Node, topic: str) -> tuple[list[str], Any]:
    """200 messages at once to a subscriber of queue size 5 that is busy with the first
    until the rest are in (or 5 s have passed): what it got, and its subscription."""
    burst, size = BURST
    got: list[str] = []

    def slow(msg: String, info: MessageInfo) -> None:
        if not got:
            deadline = time.monotonic() + 5.0
            while sub.dropped < burst - size - 1 and time.monotonic() < deadline:
                time.sleep(0.01)
        got.append(msg.data)

    sub = node.subscribe(topic, String, slow, queue_size=size)
    pub = node.publisher(topic, String)
    assert process.run_until(lambda: pub.subscriber_count() >= 1, WAIT), "no match"
    for n in range(burst):
        pub.publish(String(str(n)))
    newest = [str(n) for n in range(burst - size, burst)]
    process.run_until(lambda: got[-size:] == newest, WAIT)
    process.run_for(0.2)
    pub.close()
    return got, sub


BURST = (200, 5)
"""(messages sent at once, the subscriber's queue size)"""


def a_slow_subscriber_keeps_the_newest_of_its_queue(process: Process, node: Node) -> None:
    """A subscriber that cannot keep up loses the oldest messages, not the newest: it
    gets the last `queue_size` in order, and at most the one it was busy with besides."""
    burst, size = BURST
    got, sub = _burst(process, node, "/conformance/queue/burst")
    sub.close()
    assert got[-size:] == [str(n) for n in range(burst - size, burst)], got
    assert len(got) <= size + 1, got


def a_slow_subscriber_counts_what_it_lost(process: Process, node: Node) -> None:
    """What a slow subscriber lost shows in its `dropped` count (and in one log line),
    so a module that cannot keep up is seen."""
    got, sub = _burst(process, node, "/conformance/queue_counted/burst")
    sub.close()
    assert sub.dropped >= 1, (sub.dropped, got)


def a_goal_whose_server_closes_is_aborted(process: Process, node: Node) -> None:
    """A goal whose action server closes while it runs ends ABORTED at the client (the
    server says it is shutting down), not pending forever. (A server that dies without a
    word: LOST, after the adapter's status timeout; each adapter's own tests.)"""

    async def execute(goal: Any) -> StateMachineResult:
        await asyncio.sleep(60)
        return StateMachineResult("succeeded", "")

    server = node.action_server("/conformance/server_closes/act", StateMachineAction, execute)
    client = node.action_client("/conformance/server_closes/act", StateMachineAction)
    assert process.run(client.wait_for_server(WAIT)), "no server"
    goal = client.send_goal(StateMachineGoal("", "60", "s", "EXECUTE"))
    assert process.run(goal.wait_active(WAIT)), goal.status
    server.close()
    assert process.run(goal.wait_done(WAIT)), goal.status
    assert goal.status is GoalStatus.ABORTED, goal.status


def a_service_answers_and_a_missing_one_is_unavailable(process: Process, node: Node) -> None:
    """A call reaches the handler and its answer comes back; a call to a service nobody
    serves ends in ServiceUnavailable within its timeout."""

    def answer(request: Any) -> EmotionalStateServiceResponse:
        return EmotionalStateServiceResponse(f"echo:{request.nothing}", 0.25, -0.5, 0.0)

    server = node.serve("/conformance/service/echo", EmotionalStateService, answer)
    request = EmotionalStateServiceRequest("x")
    response = process.run(node.call("/conformance/service/echo", EmotionalStateService, request))
    assert (response.emotional_state, response.current_pleasure) == ("echo:x", 0.25), response
    try:
        process.run(
            node.call("/conformance/service/nobody", EmotionalStateService, request, timeout=1.0)
        )
    except ServiceUnavailable:
        pass
    else:
        raise AssertionError("a call to a missing service did not end in ServiceUnavailable")
    server.close()


def a_goal_succeeds_is_preempted_and_is_canceled(process: Process, node: Node) -> None:
    """An action goal runs to its result; a newer goal preempts the active one; a cancel
    preempts it; `cancel_all` preempts whatever the client had open."""

    async def execute(goal: Any) -> StateMachineResult:
        await asyncio.sleep(float(goal.goal.event))
        return StateMachineResult("succeeded", f"after {goal.goal.event}")

    node.action_server("/conformance/action/act", StateMachineAction, execute)
    client = node.action_client("/conformance/action/act", StateMachineAction)
    assert process.run(client.wait_for_server(WAIT)), "no server"

    def goal(seconds: float) -> StateMachineGoal:
        return StateMachineGoal("", str(seconds), "s", "EXECUTE")

    done = client.send_goal(goal(0.2))
    assert process.run(done.wait_done(WAIT))
    assert (done.status, getattr(done.result, "status", None)) == (
        GoalStatus.SUCCEEDED,
        "succeeded",
    ), (done.status, done.result)

    first = client.send_goal(goal(60))
    assert process.run(first.wait_active(WAIT)), first.status
    second = client.send_goal(goal(60))
    assert process.run(second.wait_active(WAIT)), second.status
    assert process.run(first.wait_done(WAIT)) and first.status is GoalStatus.PREEMPTED
    second.cancel()
    assert process.run(second.wait_done(WAIT)) and second.status is GoalStatus.PREEMPTED

    third = client.send_goal(goal(60))
    assert process.run(third.wait_active(WAIT)), third.status
    client.cancel_all()
    assert process.run(third.wait_done(WAIT)) and third.status is GoalStatus.PREEMPTED


def a_parameter_set_is_read_back(process: Process, node: Node) -> None:
    """A parameter set by a node is what a later read of it returns, structure kept;
    an unset one reads as the default."""
    value = {"speaker": ["cyborg_conversation"], "weights": [0.5, 1]}
    node.set_param("/conformance/parameter/resources", value)
    assert process.run_until(
        lambda: node.get_param("/conformance/parameter/resources", None) == value, WAIT
    ), node.get_param("/conformance/parameter/resources", None)
    assert node.get_param("/conformance/parameter/unset", "default") == "default"


EARLY = 0.02
"""Seconds of slack for 'not early': the node clock and the loop's timer clock are read
apart (on ROS they are two clocks, wall time and the loop's monotonic one)."""


def sleep_and_timers_never_come_early(process: Process, node: Node) -> None:
    """Node time drives sleeping and timers (simulated or wall, whichever the node
    follows): a sleep returns no earlier than asked by `now()`, a timer's k-th tick no
    earlier than k periods after it started (ticks keep to their grid: a late one is
    followed by its next on time), a `call_later` no sooner than its delay, and a
    canceled timer stops. Late is allowed (a loaded machine); early never."""
    ticks: list[float] = []
    later: list[float] = []
    start = node.now()
    timer = node.every(0.1, lambda: ticks.append(node.now()))
    node.call_later(0.15, lambda: later.append(node.now()))
    process.run(node.sleep(0.35))
    slept = node.now() - start
    assert slept >= 0.35 - EARLY, slept
    assert ticks and later, (ticks, later)
    early = [k for k, tick in enumerate(ticks, 1) if tick - start < k * 0.1 - EARLY]
    assert not early, (start, ticks)
    assert later[0] - start >= 0.15 - EARLY, (start, later)
    timer.cancel()
    seen = len(ticks)
    process.run(node.sleep(0.25))
    assert len(ticks) == seen and not timer.active, (seen, ticks)


PROMISES: dict[str, Callable[[Process, Node], None]] = {
    "latched": latched_topic_reaches_a_late_subscriber,
    "order": messages_of_one_sender_arrive_in_order,
    "queue": a_slow_subscriber_keeps_the_newest_of_its_queue,
    "queue_counted": a_slow_subscriber_counts_what_it_lost,
    "services": a_service_answers_and_a_missing_one_is_unavailable,
    "actions": a_goal_succeeds_is_preempted_and_is_canceled,
    "server_closes": a_goal_whose_server_closes_is_aborted,
    "parameters": a_parameter_set_is_read_back,
    "time": sleep_and_timers_never_come_early,
}
"""Every promise by a short name (the tests' ids)."""

EXCEPTIONS: dict[tuple[str, str], str] = {
    ("ros2", "queue_counted"): (
        "a ROS 2 reader keeps its last queue_size samples in DDS (KEEP_LAST) and replaces "
        "older ones there, silently: the newest are kept, as promised, but what DDS "
        "replaced never reaches the adapter to be counted"
    ),
}
"""(adapter, promise) -> why the middleware cannot keep it. Its test expects the promise
broken (a strict xfail): an adapter that starts keeping it fails, and the entry goes."""


def expected(adapter: str, name: str) -> Any:
    """The promise's test id on `adapter`: a strict xfail where EXCEPTIONS lists it."""
    import pytest

    why = EXCEPTIONS.get((adapter, name))
    if why is None:
        return name
    return pytest.param(name, marks=pytest.mark.xfail(reason=why, strict=True))


def run_all(process: Process, node: Node, only: list[str] | None = None) -> dict[str, str]:
    """Run the promises one after another: name -> "kept" or why not."""
    verdicts = {}
    for name, promise in PROMISES.items():
        if only and name not in only:
            continue
        try:
            promise(process, node)
        except AssertionError as exc:
            verdicts[name] = f"broken: {exc}"
        except Exception as exc:  # an adapter that raises breaks the promise too
            verdicts[name] = f"broken: {type(exc).__name__}: {exc}"
        else:
            verdicts[name] = "kept"
    return verdicts
