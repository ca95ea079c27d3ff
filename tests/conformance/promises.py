"""The node API's promises, written once over the node API and run on every adapter.

Each promise is a function of a running process (`run`, `run_for`, `run_until`, and
`new_node` where the process can make another node: a `Host`) and one of its nodes; it
raises AssertionError when the adapter breaks the promise. Embedded runs them in the
test's process (tests/middleware), ROS 1 against the suite's rosmaster (tests/ros; those
that end their node in a process of their own, `run_promises.py`), ROS 2 in a ROS 2
interpreter in a private network namespace (tests/ros2, through `run_promises.py`). A
difference a middleware forces is listed in `EXCEPTIONS` with its reason, not papered
over in a promise.

Names are under `/conformance/` and carry the promise's name, so promises run one
after another in one process do not hear each other.
"""

from __future__ import annotations

import asyncio
import json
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
from cyborg.node.api import MessageInfo, Node, Publisher, ServiceError, ServiceUnavailable
from tests.conformance.peer import TOLD, action_of, says_of

WAIT = 10.0
"""Seconds a promise waits for what it expects (discovery on ROS 2 takes the most)."""


class Runs(Protocol):
    """Running a process's loop (every adapter's LoopProcess and the embedded system have it)."""

    def run(self, coro: Any) -> Any: ...
    def run_for(self, seconds: float) -> None: ...
    def run_until(
        self, predicate: Callable[[], bool], timeout: float, poll: float = ...
    ) -> bool: ...


class Peer(Protocol):
    """The promises' second party (tests/conformance/peer.py), started by the adapter."""

    def kill(self) -> None:
        """Die without a word (SIGKILL; embedded: `Node.kill`)."""


class Process(Runs, Protocol):
    """What a promise needs of a process: running its loop, making another node in it
    where the middleware allows one (`new_node`), and starting the peer by name
    (`start_peer`: a process of its own on ROS, another node embedded)."""

    @property
    def new_node(self) -> Callable[[str], Node] | None:
        """Makes another node of this process by name (embedded: `system.node`; ROS 2:
        `Ros2Process.add_node`); None where the process has one node only (rospy)."""

    @property
    def start_peer(self) -> Callable[[str], Peer] | None:
        """Starts `serve_peer` on a node of the given name and returns once it serves;
        None where the adapter's test gives no peer."""


class Host:
    """A process as the promises see it: the adapter's process running the loop, how the
    adapter's test makes another node in it (None: it cannot), and how it starts the
    peer."""

    def __init__(
        self,
        process: Runs,
        new_node: Callable[[str], Node] | None = None,
        start_peer: Callable[[str], Peer] | None = None,
    ) -> None:
        self._process = process
        self._new_node = new_node
        self._start_peer = start_peer

    @property
    def new_node(self) -> Callable[[str], Node] | None:
        return self._new_node

    @property
    def start_peer(self) -> Callable[[str], Peer] | None:
        return self._start_peer

    def run(self, coro: Any) -> Any:
        return self._process.run(coro)

    def run_for(self, seconds: float) -> None:
        self._process.run_for(seconds)

    def run_until(
        self, predicate: Callable[[], bool], timeout: float, poll: float | None = None
    ) -> bool:
        if poll is None:  # the adapter's own polling period
            return self._process.run_until(predicate, timeout)
        return self._process.run_until(predicate, timeout, poll)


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


def a_subscriber_learns_who_sent_it_where_and_when(process: Process, node: Node) -> None:
    """What a subscriber learns besides the message names the sender: `sender` is the
    publishing node's resolved name, spelled as `Node.name` is on every adapter
    ('/cyborg_conformance': the gatekeepers compare it with names from the behaviour
    files), `topic` the resolved topic whatever name the subscriber gave, and `stamp`
    the receive time on the subscriber's clock, neither before the publish nor after
    the callback ran. The sender is a node of its own where the process can make one,
    so a subscriber's own name cannot pass for the sender's."""
    talker = process.new_node("cyborg_conformance_talker") if process.new_node else node
    got, sub = _heard(node, "conformance/senders/words")  # relative: the node resolves it
    pub = talker.publisher("/conformance/senders/words", String)
    assert process.run_until(lambda: pub.subscriber_count() >= 1, WAIT), "no match"
    before = node.now()
    pub.publish(String("who"))
    assert process.run_until(lambda: bool(got), WAIT), "nothing heard"
    after = node.now()
    info = got[0][1]
    assert info.sender == talker.name, (info, talker.name)
    assert info.sender.startswith("/") and "//" not in info.sender, info
    assert not info.sender.endswith("/"), info
    assert info.topic == "/conformance/senders/words", info
    assert before - EARLY <= info.stamp <= after + EARLY, (before, info, after)
    sub.close()
    pub.close()
    if talker is not node:
        talker.shutdown()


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
    word: `server_dies`.)"""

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


def a_failing_service_handler_fails_the_call(process: Process, node: Node) -> None:
    """A call whose handler raises, or returns no Response, ends in ServiceError, and
    soon: well within its timeout, the server having said so, not by waiting for an
    answer that never comes. Not in ServiceUnavailable (its subclass), which tells the
    caller that nobody serves and that waiting for a server may help. The server goes
    on answering the next good call."""

    def answer(request: Any) -> EmotionalStateServiceResponse | None:
        if request.nothing == "raise":
            raise RuntimeError("a failing handler")
        if request.nothing == "none":
            return None
        return EmotionalStateServiceResponse(f"echo:{request.nothing}", 0.25, -0.5, 0.0)

    name = "/conformance/service_errors/echo"
    server = node.serve(name, EmotionalStateService, answer)
    for failure in ("raise", "none"):
        request = EmotionalStateServiceRequest(failure)
        start = node.now()
        try:
            response = process.run(node.call(name, EmotionalStateService, request, timeout=WAIT))
        except ServiceUnavailable as exc:
            raise AssertionError(f"handler ({failure}): ServiceUnavailable: {exc}") from exc
        except ServiceError as exc:
            took = node.now() - start
            assert took < WAIT / 2, f"handler ({failure}): ServiceError after {took:.1f} s: {exc}"
        else:
            raise AssertionError(f"handler ({failure}): the call returned {response}")
        good = EmotionalStateServiceRequest("x")
        response = process.run(node.call(name, EmotionalStateService, good, timeout=WAIT))
        assert response.emotional_state == "echo:x", (failure, response)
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


def shutdown_ends_the_node(process: Process, node: Node) -> None:
    """`Node.shutdown()` ends all the node does: `closed` turns True; its tasks are
    cancelled, and one it spawns afterwards is too; its timers tick no more, nor does a
    `call_later` still pending; its
    publishers refuse to publish and its subscriptions hear nothing more; a goal it was
    serving ends ABORTED (the server says it is shutting down), at its client too, not
    pending until the client's status timeout; a second shutdown() is harmless.

    Checked on a node of its own where the process can make one. Where it cannot (rospy:
    one node per process) the node given is the one ended, so this runs last (see
    ENDS_THE_NODE), and the goal's client is that node too: closed with it, it hears
    nothing, and the goal's end is read at the server (`server_closes` is the promise
    that a closing server's client hears it)."""
    subject = process.new_node("cyborg_conformance_shutdown") if process.new_node else node
    observer = node if subject is not node else None
    ticks: list[float] = []
    timer = subject.every(0.05, lambda: ticks.append(subject.now()))
    sleeper = subject.spawn(asyncio.sleep(3600), name="conformance:sleeper")
    called: list[float] = []

    async def execute(goal: Any) -> StateMachineResult:
        await asyncio.sleep(3600)
        return StateMachineResult("succeeded", "")

    server = subject.action_server("/conformance/shutdown/act", StateMachineAction, execute)
    client = (observer or subject).action_client("/conformance/shutdown/act", StateMachineAction)
    assert process.run(client.wait_for_server(WAIT)), "no server"
    goal = client.send_goal(StateMachineGoal("", "3600", "s", "EXECUTE"))
    assert process.run(goal.wait_active(WAIT)), goal.status
    served = server.active_goal
    assert served is not None, "the server has no active goal"
    got, _sub = _heard(subject, "/conformance/shutdown/words")
    pub = subject.publisher("/conformance/shutdown/status", String)
    words: Publisher[String] | None = None
    if observer is not None:
        words = speaker = observer.publisher("/conformance/shutdown/words", String)
        assert process.run_until(lambda: speaker.subscriber_count() >= 1, WAIT), "no match"
        words.publish(String("before"))
        assert process.run_until(lambda: bool(got), WAIT), "the subscriber heard nothing"
    assert process.run_until(lambda: len(ticks) >= 2, WAIT), ticks
    assert not subject.closed and not sleeper.done()

    subject.call_later(0.1, lambda: called.append(subject.now()))  # due after the shutdown
    subject.shutdown()
    assert subject.closed
    ticked = len(ticks)
    late = subject.spawn(asyncio.sleep(3600), name="conformance:late")
    if words is not None:
        words.publish(String("after"))
    process.run_for(0.3)  # six timer periods
    assert sleeper.cancelled() and late.cancelled(), (sleeper, late)
    assert len(ticks) == ticked and not timer.active, (ticked, ticks)
    assert not called, f"a call_later made before shutdown ran after it: {called}"
    assert [text for text, _ in got] == ([] if words is None else ["before"]), got
    try:
        pub.publish(String("late"))
    except RuntimeError:
        pass
    else:
        raise AssertionError("a shut-down node's publisher published")
    assert process.run_until(lambda: served.done, WAIT), served
    assert served.status is GoalStatus.ABORTED, served
    if observer is not None:
        assert process.run(goal.wait_done(WAIT)), goal.status
        assert goal.status is GoalStatus.ABORTED, goal.status

    subject.shutdown()  # again: nothing happens
    process.run_for(0.2)
    assert subject.closed and len(ticks) == ticked, ticks
    if observer is not None:
        assert goal.status is GoalStatus.ABORTED, goal.status
        client.close()
    if words is not None:
        words.close()


def _peer(process: Process, name: str) -> Peer:
    if process.start_peer is None:
        raise AssertionError("the adapter's test gives no peer to run this promise with")
    return process.start_peer(name)


def a_message_from_another_process_names_its_sender(process: Process, node: Node) -> None:
    """A message from another process (on ROS; another node embedded) names that
    process's node as its sender, as the gatekeepers need to tell modules apart."""
    name = "cyborg_conformance_talker_apart"
    peer = _peer(process, name)
    got, sub = _heard(node, says_of(name), latched=True)
    try:
        assert process.run_until(lambda: bool(got), WAIT), "nothing heard from the peer"
        assert got[0][1].sender == "/" + name, got[0][1]
        assert got[0][1].topic == says_of(name), got[0][1]
    finally:
        sub.close()
        peer.kill()


def a_parameter_set_before_a_node_joins_is_what_it_reads(process: Process, node: Node) -> None:
    """A parameter one node set is what a node that starts later reads at its start, its
    structure kept (the controller sets the state resources before a module joins; on ROS 2
    the reader has to find the setter's value when it joins)."""
    value = {"speaker": ["cyborg_conversation"], "weights": [0.5, 1], "note": "set first"}
    node.set_param(TOLD, value)
    name = "cyborg_conformance_latecomer"
    peer = _peer(process, name)
    got, sub = _heard(node, says_of(name), latched=True)
    try:
        assert process.run_until(lambda: bool(got), WAIT), "nothing heard from the peer"
        assert json.loads(got[0][0]) == value, got[0][0]
    finally:
        sub.close()
        peer.kill()
        node.delete_param(TOLD)


def a_goal_whose_server_dies_without_a_word_is_lost(process: Process, node: Node) -> None:
    """A goal whose server dies without a word (a crash, SIGKILL) ends LOST at the client
    once the adapter's status timeout has passed (ROS: 2 s without its status; embedded:
    at once), not pending for ever: the controller then leaves the state."""
    name = "cyborg_conformance_crasher"
    peer = _peer(process, name)
    client = node.action_client(action_of(name), StateMachineAction)
    try:
        assert process.run(client.wait_for_server(WAIT)), "no server on the peer"
        goal = client.send_goal(StateMachineGoal("", "3600", "s", "EXECUTE"))
        assert process.run(goal.wait_active(WAIT)), goal.status
        peer.kill()
        assert process.run(goal.wait_done(WAIT)), goal.status
        assert goal.status is GoalStatus.LOST, (goal.status, goal.status_text)
    finally:
        peer.kill()
        client.close()


PROMISES: dict[str, Callable[[Process, Node], None]] = {
    "latched": latched_topic_reaches_a_late_subscriber,
    "order": messages_of_one_sender_arrive_in_order,
    "senders": a_subscriber_learns_who_sent_it_where_and_when,
    "senders_apart": a_message_from_another_process_names_its_sender,
    "queue": a_slow_subscriber_keeps_the_newest_of_its_queue,
    "queue_counted": a_slow_subscriber_counts_what_it_lost,
    "services": a_service_answers_and_a_missing_one_is_unavailable,
    "service_errors": a_failing_service_handler_fails_the_call,
    "actions": a_goal_succeeds_is_preempted_and_is_canceled,
    "server_closes": a_goal_whose_server_closes_is_aborted,
    "server_dies": a_goal_whose_server_dies_without_a_word_is_lost,
    "parameters": a_parameter_set_is_read_back,
    "parameters_late": a_parameter_set_before_a_node_joins_is_what_it_reads,
    "time": sleep_and_timers_never_come_early,
    "shutdown": shutdown_ends_the_node,
}
"""Every promise by a short name (the tests' ids), in the order `run_all` runs them: those
in ENDS_THE_NODE last."""

ENDS_THE_NODE = frozenset({"shutdown"})
"""Promises that end the node they are given where the process can make no other node: run
last, on a node nothing needs afterwards (ROS 1: a process of their own, as the suite's
one node serves every other ROS 1 test)."""

EXCEPTIONS: dict[tuple[str, str], str] = {
    ("ros2", "service_errors"): (
        "a ROS 2 service has no error reply, only the response: a failing handler answers "
        "the empty response (docs/ros2.md), which the caller cannot tell from an answer; "
        "not answering instead would keep the caller waiting, ours for its whole timeout "
        "and an outside one (`ros2 service call`, a non-cyborg node) for ever"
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
    """Run the promises one after another, those in ENDS_THE_NODE last: name -> "kept" or
    why not."""
    verdicts = {}
    for name, promise in sorted(PROMISES.items(), key=lambda item: item[0] in ENDS_THE_NODE):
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
