"""What the controller records and tells about each transition: the `Transition` message,
its history, its log line, the state resources topic and the in-process listeners."""

from __future__ import annotations

import json
import logging
from typing import Any

import pytest

from cyborg import names
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import Transition
from cyborg.msgs.std_msgs import String
from tests.controller.scripted import Script
from tests.controller.test_controller import Rig


def test_a_transition_is_recorded_published_and_logged_as_it_happened(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    resources: list[Any] = []
    system.node("listener").subscribe(
        names.STATE_RESOURCES_TOPIC, String, lambda m, i: resources.append(json.loads(m.data))
    )
    rig = Rig(system)
    rig.run(0.5)
    start = rig.transitions[0]
    assert (start.event, start.sender, start.from_states, start.to_states) == (
        "", "/cyborg_controller", (), ("idle",)
    )  # fmt: skip
    assert (start.queued_for, start.note) == (0.0, "")
    sent_at = rig.user.now()
    rig.send("music_play")
    rig.run(0.5)
    moved = rig.transitions[-1]
    assert (moved.event, moved.sender, moved.from_states, moved.to_states, moved.note) == (
        "music_play", "/user", ("idle",), ("music",), ""
    )  # fmt: skip
    assert moved.stamp == pytest.approx(sent_at, abs=0.05)
    assert 0.0 <= moved.queued_for < 0.05  # nothing was queued before it
    assert list(rig.controller.history) == rig.transitions
    assert rig.controller.stats.transitions == 1  # the start is not a transition
    assert resources[-1] == {"speaker": "cyborg_music"}  # as the parameter: one name, a string
    infos = [r.getMessage() for r in caplog.records if r.levelno == logging.INFO]
    assert "(start) ----> idle (from /cyborg_controller)" in infos
    assert "idle --music_play--> music (from /user)" in infos


def test_an_outcome_transition_carries_the_modules_note(system: EmbeddedSystem) -> None:
    rig = Rig(system, music=Script("abort", after=1.0))
    rig.run(0.2)
    rig.send("music_play")
    rig.run(2.0)
    back = rig.transitions[-1]
    assert (back.event, back.sender, back.to_states) == ("aborted", "/cyborg_controller", ("idle",))
    assert back.note == "goal aborted: scripted abort"


def test_listeners_hear_each_transition_and_a_failing_one_is_logged(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    rig = Rig(system)
    heard: list[Transition] = []

    def fails(_t: Transition) -> None:
        raise RuntimeError("a broken listener")

    rig.controller.on_transition(fails)
    rig.controller.on_transition(heard.append)
    active: list[str] = []
    rig.controller.on_goal_active(lambda runner: active.append(runner.spec.name))
    rig.run(0.5)
    rig.send("music_play")
    rig.run(0.5)
    assert heard == rig.transitions  # the later listener still heard both (start, music)
    assert any(r.getMessage() == "transition listener failed" for r in caplog.records)
    assert active == ["idle", "music"]  # each state's goal, as it went ACTIVE


def test_a_late_subscriber_gets_the_last_state_resources_and_transition_at_once(
    system: EmbeddedSystem,
) -> None:
    from cyborg.msgs.cyborg_controller import SystemState

    rig = Rig(system)
    rig.run(0.5)
    rig.send("music_play")
    rig.run(0.5)
    late = system.node("late")
    seen: dict[str, Any] = {}
    late.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: seen.update(state=m))
    late.subscribe(names.STATE_RESOURCES_TOPIC, String, lambda m, i: seen.update(res=m.data))
    late.subscribe(names.TRANSITION, Transition, lambda m, i: seen.update(transition=m))
    system.run_for(0.01)  # latched: nothing new is published meanwhile
    assert seen["state"] == rig.state_changes[-1]
    assert json.loads(seen["res"]) == {"speaker": "cyborg_music"}
    assert seen["transition"] == rig.transitions[-1]


def test_the_history_keeps_the_last_thousand_transitions(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.5)
    rig.send("music_play")
    rig.run(0.1)
    for _ in range(11):  # music -talk-> conversation -joke-> music, 100 at a time
        for _ in range(50):
            rig.send("talk", "joke")
        rig.run(0.5)
    history = rig.controller.history
    assert rig.controller.stats.transitions == 1101
    assert len(history) == 1000
    assert list(history) == rig.transitions[-1000:]


def test_an_error_while_processing_an_event_is_logged_and_the_controller_goes_on(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    rig = Rig(system)
    rig.run(0.5)
    fire = rig.controller.engine.fire

    def broken(event: str, **kw: Any) -> Any:
        if event == "music_play":
            raise RuntimeError("a broken engine")
        return fire(event, **kw)

    monkeypatch.setattr(rig.controller.engine, "fire", broken)
    rig.send("music_play", "talk")
    rig.run(0.5)
    failed = [r for r in caplog.records if r.levelno == logging.ERROR]
    assert [r.getMessage() for r in failed] == ["failed to process event 'music_play'"]
    assert failed[0].exc_info is not None  # with the traceback, for whoever reads the log
    assert rig.state == ("conversation",)  # the next event was processed
    assert rig.transitions[0].preempt_duration == 0.0  # the start preempted nothing


def test_in_transition_while_the_old_module_is_preempted_and_the_resources_meanwhile(
    system: EmbeddedSystem,
) -> None:
    rig = Rig(system, music=Script("ignore_cancel", after=0.0))  # takes its 1 s timeout
    controller = rig.controller
    rig.run(0.5)
    assert controller.in_transition is False
    rig.send("music_play")
    rig.run(0.5)
    assert controller.in_transition is False
    assert controller.current_resources() == {"speaker": ["cyborg_music"]}  # always lists
    rig.send("talk")
    rig.run(0.3)  # music has not confirmed its cancel yet
    assert controller.in_transition is True
    assert controller.active_leaves() == ("music",)  # the old configuration, meanwhile
    assert controller.current_resources() == {"speaker": ["cyborg_music"]}
    rig.run(2.0)
    assert controller.in_transition is False
    assert rig.state == ("conversation",)
    assert controller.current_resources() == {
        "speaker": ["cyborg_conversation", "cyborg_navigation"]
    }


def test_parallel_leaves_are_joined_with_a_plus_in_the_state_change_and_the_log(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    from cyborg.msgs.cyborg_controller import SystemState
    from tests.controller.test_controller import HIERARCHY

    caplog.set_level(logging.INFO)
    rig = Rig(system, HIERARCHY)
    rig.run(0.1)
    rig.send("both")
    rig.run(0.1)
    assert rig.state_changes[-1] == SystemState("both", "idle", "smile+hum")
    assert "idle --both--> smile+hum (from /user)" in [r.getMessage() for r in caplog.records]
    rig.send("stop")
    rig.run(0.1)
    assert rig.state_changes[-1] == SystemState("stop", "hum+smile", "idle")  # exit order
