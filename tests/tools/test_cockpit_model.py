"""The cockpit's model without a browser: state statistics, utterances settled in place,
the pinned choice, log fields, and the simulated clock held, stepped and sped up."""

from __future__ import annotations

import asyncio
import json
import socket
from typing import Any

import pytest

from cyborg import names
from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.middleware.embedded.virtual_loop import VirtualTimeLoop
from cyborg.msgs.cyborg_controller import Transition
from cyborg.msgs.std_msgs import String
from cyborg.names import CUT, DECISION, SPOKEN
from cyborg.tools.attach import emotion_table
from cyborg.tools.bridge import Bridge
from cyborg.tools.clock_control import ClockControl
from cyborg.tools.commands import CommandError, SteerClock, parse_command
from cyborg.tools.state_stats import StateStats

BEHAVIOUR = load_behaviour(default_behaviour_path())


def test_state_stats_count_entries_time_and_outcomes() -> None:
    stats = StateStats(BEHAVIOUR)
    stats.on_transition(0.0, "", [], ["idle"])
    stats.on_transition(10.0, "music_play", ["idle"], ["music"])
    changed = stats.on_transition(25.0, "succeeded", ["music"], ["idle"])
    assert set(changed) == {"music", "idle"}
    music, idle = stats.stats["music"], stats.stats["idle"]
    assert music["entered"] == 1 and music["total"] == 15.0 and music["since"] is None
    assert music["outcome"] == "succeeded"
    assert idle["entered"] == 2 and idle["since"] == 25.0 and idle["outcome"] == "preempted"
    assert music["goal"] == {
        "previous_state": "idle",
        "event": "music_play",
        "current_state": "music",
    }
    stats.on_transition(30.0, "music_play", ["idle"], ["music"])
    stats.on_transition(31.0, "aborted", ["music"], ["idle"])
    assert stats.stats["music"]["outcome"] == "aborted" and stats.stats["music"]["entered"] == 2


@pytest.fixture
def system() -> Any:
    with EmbeddedSystem(seed=1) as system:
        yield system


def test_an_utterance_is_one_entry_whose_label_changes(system: EmbeddedSystem) -> None:
    bridge = Bridge(system.node("cyborg_dashboard"), behaviour=BEHAVIOUR, emotions=emotion_table())
    seen: list[Any] = []
    bridge.add_listener(seen.extend)
    tts = system.node("cyborg_text_to_speech")
    say = system.node("cyborg_conversation").publisher(names.TEXT_TO_SPEECH, String)
    spoken = tts.publisher(SPOKEN, String)
    cut = tts.publisher(CUT, String)
    say.publish(String("Hello!"))
    say.publish(String("Bye!"))
    system.run_for(0.1)
    spoken.publish(String("Hello!"))
    cut.publish(String("Bye!"))
    system.run_for(0.1)
    assert [(u["text"], u["status"]) for u in bridge.utterances] == [
        ("Hello!", "spoken"),
        ("Bye!", "cut off"),
    ]
    updates = [d for k, d in seen if k == "utterance_status"]
    ids = {u["text"]: u["id"] for u in bridge.utterances}
    assert updates == [
        {"id": ids["Hello!"], "status": "spoken"},
        {"id": ids["Bye!"], "status": "cut off"},
    ]


def test_the_last_choice_and_log_fields(system: EmbeddedSystem) -> None:
    bridge = Bridge(system.node("cyborg_dashboard"), behaviour=BEHAVIOUR, emotions=emotion_table())
    pub = system.node("cyborg_motivator").publisher(DECISION, String)
    pub.publish(String(json.dumps({"chosen": "music_play", "reason": "r"})))
    for _ in range(60):
        pub.publish(String(json.dumps({"chosen": None, "reason": "nothing"})))
    dropped = system.node("cyborg_controller").publisher(names.DROPPED_EVENT, Transition)
    dropped.publish(Transition(event="x", sender="/cyborg_user", note="not valid in idle"))
    system.run_for(0.1)
    snap = bridge.snapshot()
    assert snap["last_choice"]["chosen"] == "music_play"
    assert len(snap["decisions"]) == 61
    entry = snap["log"][-1]
    assert entry["kind"] == "dropped" and entry["level"] == "warning"
    assert entry["node"] == "/cyborg_user"  # who sent the refused event


def test_clock_commands_are_checked() -> None:
    assert parse_command({"cmd": "clock", "action": "pause"}) == SteerClock("pause")
    assert parse_command({"cmd": "clock", "action": "step", "seconds": 2}) == SteerClock("step", 2)
    assert parse_command({"cmd": "clock", "action": "speed", "speed": None}) == SteerClock(
        "speed", None
    )
    for bad in (
        {"cmd": "clock", "action": "rewind"},
        {"cmd": "clock", "action": "step", "seconds": 0},
        {"cmd": "clock", "action": "step", "seconds": float("nan")},
        {"cmd": "clock", "action": "speed", "speed": 5000},
        {"cmd": "clock", "action": "speed", "speed": True},
    ):
        with pytest.raises(CommandError):
            parse_command(bad)


def test_a_paused_loop_holds_time_but_serves_io_and_steps_exactly() -> None:
    loop = VirtualTimeLoop(rate=None, start=100.0)
    clock = ClockControl(loop)
    a, b = socket.socketpair()
    got: list[float] = []
    fired: list[float] = []

    async def main() -> None:
        loop.call_later(5.0, lambda: fired.append(loop.time()))
        clock.pause()
        loop.add_reader(a.fileno(), lambda: (a.recv(10), got.append(loop.time())))
        loop.call_soon(b.send, b"x")  # I/O while paused is still served
        while not got:
            await asyncio.sleep(0)
        assert got == [100.0] and not fired  # no time passed, the timer did not fire
        clock.step(2.0)
        await asyncio.sleep(2.0)  # runs on the granted step, flat out
        assert loop.time() == pytest.approx(102.0) and loop.step_left == 0 and not fired
        assert loop.paused
        clock.resume()
        await asyncio.sleep(10.0)
        assert fired == [pytest.approx(105.0)]

    try:
        loop.run_until_complete(main())
    finally:
        loop.remove_reader(a.fileno())
        a.close()
        b.close()
        loop.close()
    assert clock.status(1.0)["controllable"] and clock.status(1.0)["simulated"]


def test_the_clock_of_a_wall_time_loop_cannot_be_steered() -> None:
    loop = asyncio.new_event_loop()
    try:
        clock = ClockControl(loop)
        assert clock.status(5.0) == {
            "now": 5.0,
            "controllable": False,
            "paused": False,
            "speed": 1.0,
            "simulated": False,  # the page labels it "wall clock", not "sim clock"
        }
        with pytest.raises(ValueError, match="cannot be steered"):
            clock.pause()
    finally:
        loop.close()


def test_on_ros_simulated_time_pause_and_speed_go_to_the_clock_process() -> None:
    from cyborg.middleware.sim_loop import SimTimeLoop

    loop = SimTimeLoop()
    sent: list[float] = []
    try:
        clock = ClockControl(loop, sent.append)
        assert clock.controllable and clock.status(0.0)["kind"] == "ros"
        assert clock.status(0.0)["simulated"]  # ROS /clock: simulated time
        clock.set_speed(5.0)
        clock.pause()
        assert clock.status(0.0)["paused"]
        clock.resume()
        assert sent == [5.0, 0.0, 5.0]  # resume goes back to the speed set
        with pytest.raises(ValueError, match="embedded"):
            clock.step(1.0)
        with pytest.raises(ValueError, match="give a speed"):
            clock.set_speed(None)
        wall = asyncio.new_event_loop()  # wall time: nothing to send the speed to
        try:
            assert ClockControl(wall, sent.append).publish_speed is None
        finally:
            wall.close()
    finally:
        loop.close()


def test_a_collapsed_state_is_one_node_with_its_leaves_edges() -> None:
    from cyborg.controller.graph import behaviour_to_dot
    from cyborg.tools import graph_view

    dot = behaviour_to_dot(BEHAVIOUR, compact=True, collapsed={"navigation"})
    assert "cluster_navigation" not in dot and "navigation_moving" not in dot
    assert '\tnavigation [label="navigation (+3)"' in dot
    edges = [line.strip() for line in dot.splitlines() if "->" in line]
    assert len(edges) == len(set(edges))  # the children's shared edges drawn once
    assert any(e.startswith("idle -> navigation ") for e in edges)
    assert not any(e.startswith("navigation -> navigation ") for e in edges)
    full = behaviour_to_dot(BEHAVIOUR, compact=True)
    assert "cluster_navigation" in full and behaviour_to_dot(BEHAVIOUR, compact=True) == full
    with pytest.raises(ValueError, match="not a compound or parallel state: idle"):
        graph_view.view_svg(BEHAVIOUR, ["idle"])
