"""Checks of the ROS 2 adapter run as a ROS 2 node (`checks.py CHECK`) against `peers.py echo`.

Each prints one line per observation ("KEY value") for the test to judge, and exits 0.
"""

from __future__ import annotations

import asyncio
import sys
import threading
import time
from typing import Any

from tests.greeter_walk import (
    GREETER,
    WAVER,
    AddedModule,
    enter_greeter,
    leave_greeter,
    say,
    take_over_everywhere,
)


def _process(name: str = "cyborg_check", sim_time: bool | None = None) -> Any:
    from cyborg.middleware.ros2.node import Ros2Process

    return Ros2Process(name, sim_time=sim_time)


def _wait_peer(process: Any, timeout: float = 30.0) -> None:
    node_names = lambda: {n for n, _ in process.node.rcl.get_node_names_and_namespaces()}  # noqa: E731
    if not process.run_until(lambda: "cyborg_peer" in node_names(), timeout, poll=0.05):
        raise SystemExit("the peer did not come up")


def topics() -> None:
    from cyborg.msgs.std_msgs import String

    process = _process()
    node = process.node
    got: list[tuple[str, str]] = []
    sent: list[float | None] = []

    def heard(msg: String, info: Any) -> None:
        got.append((msg.data, info.sender))
        sent.append(info.sent)

    node.subscribe("/peer/out", String, heard)
    pub = node.publisher("/peer/in", String)
    _wait_peer(process)
    process.run_until(lambda: pub.subscriber_count() > 0, 20, poll=0.05)
    deadline = time.monotonic() + 20
    while not got and time.monotonic() < deadline:
        pub.publish(String("hi"))
        process.run_until(lambda: bool(got), 0.5, poll=0.01)
    data, sender = got[0] if got else ("", "")
    say("ECHO", data)
    say("SENDER", sender)
    # when the peer sent it, on its wall clock (the gatekeepers judge by it)
    say("SENT_AGO", "none" if not sent or sent[0] is None else 0 <= time.time() - sent[0] < 5)
    process.shutdown()


def callback_fails() -> None:
    """A callback raising inside rclpy's executor (as rclpy's own can) leaves the node
    hearing: topics still arrive on the loop afterwards."""
    from std_msgs.msg import String as RosString

    from cyborg.msgs.std_msgs import String

    process = _process()
    node = process.node
    failures = []

    def fail(msg: object) -> None:
        failures.append(msg)
        raise RuntimeError("a failing callback")

    node.rcl.create_subscription(RosString, "/peer/out", fail, 10)
    got: list[str] = []
    node.subscribe("/peer/out", String, lambda m, i: got.append(m.data))
    pub = node.publisher("/peer/in", String)
    _wait_peer(process)
    process.run_until(lambda: pub.subscriber_count() > 0, 20, poll=0.05)
    deadline = time.monotonic() + 30
    while len(got) < 3 and time.monotonic() < deadline:
        pub.publish(String("hi"))
        process.run_until(lambda: len(got) >= 3, 0.5, poll=0.01)
    say("FAILURES", len(failures) >= 3)
    say("HEARD", len(got) >= 3)
    say("SPINNING", process.node.spin.thread.is_alive())
    process.shutdown()


def composed_apart() -> None:
    """Two nodes of one process: while a callback of one is busy, the other still hears
    (each node has its own executor, as it would in a process of its own)."""
    from std_msgs.msg import String as RosString

    from cyborg.msgs.std_msgs import String

    process = _process()
    other = process.add_node("cyborg_check_other")
    busy = threading.Event()

    def hold(msg: object) -> None:
        busy.set()
        time.sleep(2.0)

    process.node.rcl.create_subscription(RosString, "/check/busy", hold, 10)
    heard: list[float] = []
    other.subscribe("/check/ping", String, lambda m, i: heard.append(time.monotonic()))
    to_busy = other.rcl.create_publisher(RosString, "/check/busy", 10)
    ping = process.node.publisher("/check/ping", String)
    matched = lambda: to_busy.get_subscription_count() > 0 and ping.subscriber_count() > 0  # noqa: E731
    process.run_until(matched, 20, poll=0.05)
    to_busy.publish(RosString(data="hold"))
    process.run_until(busy.is_set, 5, poll=0.01)
    sent = time.monotonic()
    ping.publish(String("hi"))
    process.run_until(lambda: bool(heard), 1.5, poll=0.01)
    say("BUSY", busy.is_set())
    say("HEARD_WHILE_BUSY", bool(heard) and heard[0] - sent < 1.0)
    process.shutdown()


def executing_at_once() -> None:
    """A goal to a server that holds no other is EXECUTING without the loop (busy with the
    rest of a composed process's modules: here not run at all); a goal that must preempt
    the active one first waits for the core, on the loop."""
    from action_msgs.msg import GoalStatusArray
    from rclpy.action import ActionClient
    from rclpy.action.client import qos_profile_action_status_default

    from cyborg.middleware.ros2.convert import action_class
    from cyborg.msgs.cyborg_controller import StateMachineAction

    process = _process()
    client_node = process.add_node("cyborg_check_client")
    started: list[str] = []

    async def run_until_canceled(goal: Any) -> None:
        started.append(goal.goal.current_state)
        await asyncio.Event().wait()

    process.node.action_server("/check/act", StateMachineAction, run_until_canceled)
    executing: set[bytes] = set()

    def on_status(msg: Any) -> None:
        executing.update(bytes(s.goal_info.goal_id.uuid) for s in msg.status_list if s.status == 2)

    client_node.rcl.create_subscription(
        GoalStatusArray, "/check/act/_action/status", on_status, qos_profile_action_status_default
    )
    ros_action = action_class(StateMachineAction)
    client = ActionClient(client_node.rcl, ros_action, "/check/act")
    process.run_until(lambda: client.server_is_ready(), 20, poll=0.05)

    def send(state: str) -> bytes:
        goal = ros_action.Goal(current_state=state)
        future = client.send_goal_async(goal)
        deadline = time.monotonic() + 10
        while not future.done() and time.monotonic() < deadline:
            time.sleep(0.01)  # the loop does not run: only the executors' threads
        return bytes(future.result().goal_id.uuid)

    def seen_without_loop(goal_id: bytes, seconds: float) -> bool:
        deadline = time.monotonic() + seconds
        while goal_id not in executing and time.monotonic() < deadline:
            time.sleep(0.01)
        return goal_id in executing

    first = send("first")
    say("FIRST_EXECUTING_WITHOUT_LOOP", seen_without_loop(first, 3.0))
    say("FIRST_STARTED_WITHOUT_LOOP", bool(started))
    process.run_until(lambda: started == ["first"], 5, poll=0.01)
    second = send("second")
    say("SECOND_EXECUTING_WITHOUT_LOOP", seen_without_loop(second, 1.0))
    process.run_until(lambda: second in executing and started == ["first", "second"], 5)
    say("SECOND_EXECUTING_AFTER", second in executing and started == ["first", "second"])
    process.shutdown()


def services() -> None:
    from cyborg.msgs.cyborg_controller import EmotionalStateService, EmotionalStateServiceRequest
    from cyborg.node.api import ServiceUnavailable

    process = _process()
    node = process.node
    _wait_peer(process)
    answer = process.run(node.call("/peer/srv", EmotionalStateService,
                                   EmotionalStateServiceRequest("x"), timeout=20))  # fmt: skip
    say("ANSWER", f"{answer.emotional_state} {answer.current_pleasure} {answer.current_arousal}")
    failed = process.run(node.call("/peer/srv", EmotionalStateService,
                                   EmotionalStateServiceRequest("fail"), timeout=10))  # fmt: skip
    say("FAILED", repr(failed.emotional_state))
    try:
        process.run(node.call("/nobody/srv", EmotionalStateService,
                              EmotionalStateServiceRequest("x"), timeout=1.0))  # fmt: skip
        say("MISSING", "answered")
    except ServiceUnavailable as exc:
        say("MISSING", f"unavailable: {exc}")
    process.shutdown()


def busy() -> None:
    """Two slow service calls at once, and the peer echoes topics meanwhile: a handler
    waiting on the loop holds no executor (rclpy's executor is single-threaded here)."""
    import asyncio

    from cyborg.msgs.cyborg_controller import EmotionalStateService, EmotionalStateServiceRequest
    from cyborg.msgs.std_msgs import String

    process = _process()
    node = process.node
    echoes: list[float] = []
    node.subscribe("/peer/out", String, lambda m, i: echoes.append(time.monotonic()))
    pub = node.publisher("/peer/in", String)
    _wait_peer(process)
    process.run_until(lambda: pub.subscriber_count() > 0, 20, poll=0.05)
    process.run(node.call("/peer/slow", EmotionalStateService,
                          EmotionalStateServiceRequest("0"), timeout=20))  # fmt: skip
    round_trips: list[float] = []

    async def echo_meanwhile(calls: asyncio.Future[Any]) -> None:
        while not calls.done():
            sent, heard = time.monotonic(), len(echoes)
            pub.publish(String("ping"))
            while len(echoes) == heard and time.monotonic() - sent < 3.0:
                await asyncio.sleep(0.005)
            round_trips.append(time.monotonic() - sent)
            await asyncio.sleep(0.05)

    async def both() -> tuple[list[str], float]:
        start = time.monotonic()
        calls = asyncio.gather(*(node.call("/peer/slow", EmotionalStateService,
                                           EmotionalStateServiceRequest("1.5"), timeout=10)
                                 for _ in range(2)))  # fmt: skip
        await echo_meanwhile(calls)
        return [a.emotional_state for a in await calls], time.monotonic() - start

    answers, took = process.run(both())
    say("ANSWERS", " ".join(answers))
    say("CONCURRENT", took < 2.7)  # one after the other would be 3 s
    say("ECHOES", len(round_trips) >= 5 and max(round_trips) < 1.0)
    process.shutdown()


def actions() -> None:
    from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineGoal

    process = _process()
    node = process.node
    _wait_peer(process)
    client = node.action_client("/peer/act", StateMachineAction)
    say("SERVER", process.run(client.wait_for_server(20)))

    def goal(seconds: float) -> StateMachineGoal:
        return StateMachineGoal("", str(seconds), "s", "EXECUTE")

    feedback: list[Any] = []
    done = client.send_goal(goal(1.5), on_feedback=lambda g, f: feedback.append(f))
    process.run(done.wait_done(20))
    result = done.result
    message = getattr(result, "message", "")
    say("SUCCEEDED", f"{done.status.name} {message} feedback={len(feedback)}")

    first = client.send_goal(goal(60))
    say("FIRST_ACTIVE", process.run(first.wait_active(10)))
    second = client.send_goal(goal(60))
    say("SECOND_ACTIVE", process.run(second.wait_active(10)))
    process.run(first.wait_done(10))
    say("FIRST", first.status.name)
    second.cancel()
    process.run(second.wait_done(10))
    say("CANCELED", second.status.name)

    third = client.send_goal(goal(60))
    process.run(third.wait_active(10))
    client.cancel_all()
    process.run(third.wait_done(10))
    say("CANCEL_ALL", third.status.name)
    say("KEPT", _goals_listed_later(process, client, goal(60)))
    process.shutdown()


def slow_requests() -> None:
    """Goals, cancels and results whose request takes 50 ms to leave rclpy's send call (a
    thread switch at the wrong moment, made certain): the executor thread has the server's
    answer before rclpy has noted the request's sequence number, and nothing is lost."""
    from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineGoal

    process = _process()
    _wait_peer(process)
    client = process.node.action_client("/peer/act", StateMachineAction)
    process.run(client.wait_for_server(20))
    rcl_client = client._client
    rcl_client._client_handle = _SlowSends(rcl_client._client_handle)
    goal = lambda seconds: StateMachineGoal("", str(seconds), "s", "EXECUTE")  # noqa: E731
    quick = client.send_goal(goal(0.2))
    say("QUICK", process.run(quick.wait_done(10)) and quick.status.name)
    long = client.send_goal(goal(60))
    say("ACTIVE", process.run(long.wait_active(10)))
    long.cancel()
    say("CANCELED", process.run(long.wait_done(10)) and long.status.name)
    process.shutdown()


class _SlowSends:
    """An rcl action client whose requests return 50 ms after they went out."""

    def __init__(self, handle: Any) -> None:
        self._handle = handle

    def __getattr__(self, name: str) -> Any:
        attribute = getattr(self._handle, name)
        if not name.startswith("send_"):
            return attribute

        def slow(*args: Any) -> Any:
            sequence = attribute(*args)
            time.sleep(0.05)
            return sequence

        return slow


def _goals_listed_later(process: Any, client: Any, goal: Any) -> int:
    """How many goals the server's status lists once its finished ones are past keeping."""
    from action_msgs.msg import GoalStatus, GoalStatusArray
    from rclpy.action.client import qos_profile_action_status_default

    from cyborg.middleware.ros2.actions import RESULT_KEPT_SECONDS

    lists: list[list[int]] = []
    process.node.rcl.create_subscription(
        GoalStatusArray, "/peer/act/_action/status",
        lambda msg: lists.append([s.status for s in msg.status_list]),
        qos_profile_action_status_default,
    )  # fmt: skip
    time.sleep(2 * RESULT_KEPT_SECONDS + 1.0)  # rcl expires on a timer of that period: up to twice
    lists.clear()
    fresh = client.send_goal(goal)
    process.run(fresh.wait_active(10))
    executing = lambda: any(GoalStatus.STATUS_EXECUTING in codes for codes in lists)  # noqa: E731
    process.run_until(executing, 10.0)
    listed = next(len(codes) for codes in lists if GoalStatus.STATUS_EXECUTING in codes)
    fresh.cancel()
    process.run(fresh.wait_done(10))
    return listed


def sim_time() -> None:
    from cyborg.msgs.cyborg_controller import EmotionalStateService, EmotionalStateServiceRequest

    process = _process(sim_time=True)
    node = process.node
    _wait_peer(process)
    say("OURS", f"{node.now():.1f}")
    answer = process.run(node.call("/peer/now", EmotionalStateService,
                                   EmotionalStateServiceRequest(""), timeout=20))  # fmt: skip
    say("PEER", f"{float(answer.emotional_state):.1f}")
    before = node.now()
    wall = time.monotonic()
    process.run_for(10.0)  # 2 wall seconds: a scheduling hiccup of the VM does not dominate
    say("RATE", f"{(node.now() - before) / (time.monotonic() - wall):.1f}")
    process.shutdown()


def parameters() -> None:
    from rclpy.parameter_client import AsyncParameterClient

    process = _process()
    node = process.node
    _wait_peer(process)
    process.run_until(lambda: node.get_param("/state_resources", None) is not None, 20, poll=0.05)
    say("SEEN", node.get_param("/state_resources", None))
    client = AsyncParameterClient(node.rcl, "/cyborg_peer")
    process.run_until(lambda: client.services_are_ready(), 20, poll=0.05)
    values = process.run(node.bridge(client.get_parameters(["state_resources"])))
    say("DECLARED", values.values[0].string_value)
    node.set_param("/mine", [1, 2])
    say("MINE", node.get_param("/mine"))
    process.shutdown()


def gatekeeper() -> None:
    """As the controller: `allowed_talker` holds the speaker, `other_talker` does not."""
    from cyborg import names
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SPEAK, TEXT_TO_SPEECH

    process = _process("cyborg_controller")
    node = process.node
    heard: list[str] = []
    node.subscribe(SPEAK, String, lambda m, i: heard.append(m.data))
    state = node.publisher(names.STATE_CHANGE, SystemState, latch=True)
    node_names = lambda: {n for n, _ in node.rcl.get_node_names_and_namespaces()}  # noqa: E731
    wanted = {"cyborg_gatekeeper_speaker", "allowed_talker", "other_talker"}
    if not process.run_until(lambda: wanted <= node_names(), 60, poll=0.05):
        raise SystemExit(f"missing nodes: {wanted - node_names()}")
    process.run_until(lambda: node.rcl.count_publishers(SPEAK) > 0, 30, poll=0.05)
    node.set_param(names.STATE_RESOURCES, {"speaker": ["allowed_talker"]})
    state.publish(SystemState("go", "idle", "talking"))
    process.run_until(lambda: "from allowed" in heard, 30, poll=0.05)
    process.run_for(3.0)  # both talkers publish twice a second meanwhile
    say("HEARD", sorted(set(heard)))
    say("COUNT", len(heard))
    say("INPUT_PUBLISHERS", node.rcl.count_publishers(TEXT_TO_SPEECH))
    process.shutdown()


def greeter() -> None:
    """Beside `cyborg ros2 up` (controller, idle, speaker gatekeeper) and the plain rclpy
    greeter: greet, see it entered and speaking through the gatekeeper, then stop it with
    the valid event `greeter_stop`."""
    from cyborg import names
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SPEAK, TEXT_TO_SPEECH

    process = _process("cyborg_user")
    node = process.node
    states: list[SystemState] = []
    spoken: list[tuple[str, str]] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    said: list[tuple[str, str]] = []
    speak = node.subscribe(SPEAK, String, lambda m, i: spoken.append((m.data, i.sender)))
    hear = node.subscribe(TEXT_TO_SPEECH, String, lambda m, i: said.append((m.data, i.sender)))
    text = node.publisher(names.TEXT_FROM_SPEECH, String)
    event = node.publisher(names.REGISTER_EVENT, String)
    node_names = lambda: {n for n, _ in node.rcl.get_node_names_and_namespaces()}  # noqa: E731
    wanted = {"cyborg_greeter", "cyborg_controller", "cyborg_idle", "cyborg_gatekeeper_speaker"}
    if not process.run_until(lambda: wanted <= node_names(), 90, poll=0.05):
        raise SystemExit(f"missing nodes: {wanted - node_names()}")

    # our readers matched the gatekeeper's and the greeter's writers (discovery is done)
    def matched() -> bool:
        readers = (speak._sub, hear._sub)  # type: ignore[attr-defined]
        return all(r.get_publisher_count() > 0 for r in readers)

    process.run_until(matched, 30, poll=0.05)

    # and the others found each other: the greeter speaks once, as soon as it is entered,
    # and a volatile topic's message before its reader matched is lost (ROS 2 semantics)
    def endpoints(topic: str, publishers: bool) -> set[str]:
        rcl = node.rcl
        infos = (rcl.get_publishers_info_by_topic if publishers
                 else rcl.get_subscriptions_info_by_topic)(topic)  # fmt: skip
        return {info.node_name for info in infos}

    def connected() -> bool:
        return (
            "cyborg_greeter" in endpoints(TEXT_TO_SPEECH, True)
            and "cyborg_gatekeeper_speaker" in endpoints(TEXT_TO_SPEECH, False)
            and "cyborg_greeter" in endpoints(names.TEXT_FROM_SPEECH, False)
            and "cyborg_greeter" in endpoints(names.REGISTER_EVENT, True)
            and "cyborg_controller" in endpoints(names.REGISTER_EVENT, False)
        )

    process.run_until(connected, 30, poll=0.05)
    process.run_for(1.0)
    enter_greeter(process, states, text)
    process.run_until(lambda: bool(spoken), 20, poll=0.05)
    say("SAID", said[0] if said else "nothing")
    say("SPOKEN", spoken[0] if spoken else "nothing")
    leave_greeter(process, states, event)
    process.shutdown()


def live_change() -> None:
    """Beside the controller, idle, the conversation and the waver as separate nodes (the
    waver's state not in the behaviour): in a conversation, a broken fragment sends nothing;
    the waver's state added with `cyborg behaviour apply --ros2` leaves the conversation's
    goal running, "can you wave?" takes the new transition, undo is refused in it."""
    import subprocess
    import tempfile
    from pathlib import Path

    from cyborg import names
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from tests.ros2.netns import REPO

    process = _process("cyborg_user")
    node = process.node
    states: list[SystemState] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    speech = node.publisher(names.TEXT_FROM_SPEECH, String)
    node_names = lambda: {n for n, _ in node.rcl.get_node_names_and_namespaces()}  # noqa: E731
    wanted = {"cyborg_controller", "cyborg_idle", "cyborg_waver", "cyborg_conversation"}
    if not process.run_until(lambda: wanted <= node_names(), 90, poll=0.05):
        raise SystemExit(f"missing nodes: {wanted - node_names()}")
    if not process.run_until(lambda: any(s.to_system_state == "idle" for s in states), 60):
        raise SystemExit("the controller did not enter idle")
    process.run_until(lambda: speech.subscriber_count() >= 2, 20, poll=0.05)
    process.run_for(1.0)
    speech.publish(String("Hello"))
    if not process.run_until(lambda: states[-1].to_system_state == "conversation", 30):
        raise SystemExit(f"no conversation: {states}")
    process.run_for(1.0)
    seen = len(states)

    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        argv = [sys.executable, "-m", "cyborg.cli.main", "behaviour", *args, "--ros2"]
        return subprocess.run(argv, capture_output=True, text=True, timeout=60, check=False)

    default = REPO / "src" / "cyborg" / "data" / "behaviours" / "default.yaml"
    with tempfile.TemporaryDirectory() as tmp:
        broken = Path(tmp) / "broken.yaml"
        broken.write_text("version: 1\nstates:\n  waving: {action: cyborg_waver/wave}\n")
        failed = cli("apply", str(default), "--add", str(broken))
        say("BROKEN", f"{failed.returncode} {f'{broken}:3' in failed.stderr}")
    applied = cli(
        "apply", str(default), "--add", str(REPO / "examples" / "node_api_module" / "waver.yaml")
    )
    say("APPLY_RC", applied.returncode)
    say("APPLY_OUT", applied.stdout.replace("\n", " | ") + applied.stderr[-500:])
    process.run_for(1.0)
    say("KEPT", len(states) == seen)
    speech.publish(String("Can you wave?"))
    process.run_until(lambda: any(s.to_system_state == "waving" for s in states), 15)
    entered = [s for s in states if s.to_system_state == "waving"]
    say("ENTERED", f"{entered[0].event} {entered[0].from_system_state}" if entered else "no")
    refused = cli("undo")  # the waver waits ~5 s for its line: no text-to-speech here
    say("REFUSED", f"{refused.returncode} {refused.stderr.strip()[-200:]}")
    process.run_until(lambda: states[-1].to_system_state != "waving", 30)
    undone = cli("undo")
    say("UNDO", f"{undone.returncode} {undone.stdout.replace(chr(10), ' | ')}")
    process.shutdown()


def whole_system(module: AddedModule) -> None:
    """Beside `cyborg ros2 up --add FRAGMENT` (every module, motivator included) and the
    example module (the plain rclpy greeter, or the node-API waver as a plugin): ask for
    its state wherever the robot is free to talk (`take_over_everywhere`)."""
    from cyborg import names
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SET_EMOTIONAL_STATE, SPEAK, TEXT_TO_SPEECH

    process = _process("cyborg_user")
    node = process.node
    states: list[SystemState] = []
    said: list[tuple[str, str]] = []
    spoken: list[str] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    node.subscribe(TEXT_TO_SPEECH, String, lambda m, i: said.append((m.data, i.sender)))
    node.subscribe(SPEAK, String, lambda m, i: spoken.append(m.data))
    text = node.publisher(names.TEXT_FROM_SPEECH, String)
    event = node.publisher(names.REGISTER_EVENT, String)
    emotion = node.publisher(SET_EMOTIONAL_STATE, String)

    def endpoints(topic: str, publishers: bool) -> set[str]:
        rcl = node.rcl
        infos = (rcl.get_publishers_info_by_topic if publishers
                 else rcl.get_subscriptions_info_by_topic)(topic)  # fmt: skip
        return {info.node_name for info in infos}

    def connected() -> bool:  # the greeter and the modules found each other and us
        return (
            {module.node, "cyborg_conversation", "cyborg_navigation"}
            <= endpoints(names.TEXT_FROM_SPEECH, False)
            and module.node in endpoints(TEXT_TO_SPEECH, True)
            and "cyborg_gatekeeper_speaker" in endpoints(TEXT_TO_SPEECH, False)
            and "cyborg_gatekeeper_speaker" in endpoints(SPEAK, True)
            and module.node in endpoints(names.REGISTER_EVENT, True)
            and "cyborg_controller" in endpoints(names.REGISTER_EVENT, False)
            and "cyborg_emotion" in endpoints(SET_EMOTIONAL_STATE, False)
            and "cyborg_motivator" in endpoints(names.STATE_CHANGE, False)
        )

    if not process.run_until(connected, 150, poll=0.1):
        raise SystemExit("the system did not come up")
    process.run_for(1.0)

    def wandering() -> bool:
        return bool(node.get_param("/cyborg_navigation/wandering", False))

    def ask() -> None:
        text.publish(String(module.request))

    take_over_everywhere(
        process, states, said, spoken, ask, text, event, emotion, wandering, module
    )
    process.shutdown()


if __name__ == "__main__":
    {
        "topics": topics,
        "callback_fails": callback_fails,
        "composed_apart": composed_apart,
        "executing_at_once": executing_at_once,
        "slow_requests": slow_requests,
        "services": services,
        "busy": busy,
        "actions": actions,
        "sim_time": sim_time,
        "parameters": parameters,
        "gatekeeper": gatekeeper,
        "greeter": greeter,
        "live_change": live_change,
        "whole_greeter": lambda: whole_system(GREETER),
        "whole_waver": lambda: whole_system(WAVER),
    }[sys.argv[1]]()
