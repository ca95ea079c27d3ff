"""The motivator node on the embedded middleware, with the real emotion system."""

from __future__ import annotations

import itertools
import json
import logging
import sqlite3
from pathlib import Path

import pytest

from cyborg.behaviour.model import Behaviour, StateSpec
from cyborg.emotion.node import EmotionSystem
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore
from cyborg.msgs.cyborg_controller import EmotionalFeedback, SystemState
from cyborg.msgs.std_msgs import String
from cyborg.names import DECISION, EMOTIONAL_FEEDBACK, REGISTER_EVENT, STATE_CHANGE
from cyborg.node.api import MessageInfo


class FakeController:
    """Publishes the state (latched) and records what the motivator sends.

    With `takes_events` it acknowledges every event with a state change that stays
    in the current state, as a controller taking the event would announce it."""

    def __init__(self, system: EmbeddedSystem, takes_events: bool = True) -> None:
        self.node = system.node("fake_controller")
        self.takes_events = takes_events
        self.state = ""
        self.state_pub = self.node.publisher(STATE_CHANGE, SystemState, latch=True)
        self.events: list[str] = []
        self.feedback: list[EmotionalFeedback] = []
        self.decisions: list[dict] = []
        self.node.subscribe(REGISTER_EVENT, String, self._on_event)
        self.node.subscribe(EMOTIONAL_FEEDBACK, EmotionalFeedback, self._on_feedback)
        self.node.subscribe(DECISION, String, self._on_decision)

    def enter(self, state: str, event: str = "") -> None:
        self.state = state
        self.state_pub.publish(SystemState(event, "", state))

    def _on_event(self, msg: String, info: MessageInfo) -> None:
        self.events.append(msg.data)
        if self.takes_events:
            self.state_pub.publish(SystemState(msg.data, self.state, self.state))

    def _on_feedback(self, msg: EmotionalFeedback, info: MessageInfo) -> None:
        self.feedback.append(msg)

    def _on_decision(self, msg: String, info: MessageInfo) -> None:
        self.decisions.append(json.loads(msg.data))


def start(system: EmbeddedSystem, store: MotivatorStore, takes_events: bool = True, **kw: object):
    controller = FakeController(system, takes_events)
    emotion = EmotionSystem(system.node("cyborg_emotion"))
    motivator = Motivator(system.node("cyborg_motivator"), store, **kw)  # type: ignore[arg-type]
    return controller, emotion, motivator


def test_waits_for_the_state_and_says_so(system: EmbeddedSystem, store: MotivatorStore) -> None:
    controller, _, _ = start(system, store)
    system.run_for(2.5)
    assert controller.events == []
    assert controller.decisions[0]["chosen"] is None
    assert "not known" in controller.decisions[0]["reason"]


def test_chooses_in_idle_publishes_event_reward_and_breakdown(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, emotion, motivator = start(system, store)
    controller.enter("idle")
    system.run_for(2.1)
    assert controller.events == ["navigation_emotional"]
    assert controller.feedback[0].delta_arousal == pytest.approx(0.05)
    decision = controller.decisions[-1]
    assert decision["state"] == "idle" and decision["chosen"] == "navigation_emotional"
    assert decision["candidates_total"] == 2
    first = decision["candidates"][0]
    assert first["event"] == "navigation_emotional" and first["verdict"] == "chosen"
    assert first["R"] == pytest.approx(0.015) and first["cost"] == 0.0
    assert set(first) >= {"r", "change", "saturation", "saturation_after", "eligible"}
    assert first["saturation_after"] == pytest.approx(0.33)
    assert decision["candidates"][1]["verdict"] == "smaller reward than the winner"
    system.run_for(0.1)
    assert emotion.pad.arousal == pytest.approx(0.05, abs=1e-6)  # the reward reached it
    assert motivator.pad[1] == pytest.approx(0.05, abs=1e-6)  # and came back
    saved = {e.event: e.saturation for e in store.events()}
    assert saved["navigation_emotional"] == pytest.approx(0.33)


def test_decides_on_the_node_clock(system: EmbeddedSystem, store: MotivatorStore) -> None:
    controller, _, _ = start(system, store, period=2.0)
    controller.enter("idle")  # events to choose from, saturations moving: each period decides
    system.run_for(10.05)
    assert len(controller.decisions) == 5
    assert [d["stamp"] for d in controller.decisions] == pytest.approx(
        [controller.decisions[0]["stamp"] + 2.0 * i for i in range(5)]
    )
    assert all(d["candidates_total"] > 0 for d in controller.decisions)


def test_in_a_state_without_events_it_decides_once_until_the_state_changes(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, motivator = start(system, store, period=2.0)
    controller.enter("navigation_moving")
    system.run_for(10.05)
    [decision] = controller.decisions  # the next four would only have repeated it
    assert "no motivational events" in decision["reason"]
    assert motivator.skipped == 4
    controller.enter("joke")
    system.run_for(2.0)
    assert len(controller.decisions) == 2  # the next period after the change decides
    assert controller.decisions[-1]["state"] == "joke"
    assert controller.decisions[-1]["stamp"] - decision["stamp"] == pytest.approx(10.0)


QUESTIONS = ("joke_tell", "weather_tell", "selfie_take", "simon_says_play", "follower_follow")


def test_conversation_questions_take_turns(system: EmbeddedSystem, store: MotivatorStore) -> None:
    # five equally rewarding questions (independent of the shipped defaults' tuning)
    for event in store.events("conversation"):
        store.remove_event("conversation", event.event)
    for event in QUESTIONS:
        store.add_event("conversation", event, 0.02, 0.02, 0.0)
    controller, _, _ = start(system, store, period=1.0)
    controller.enter("conversation")
    system.run_for(30.05)
    chosen = controller.events
    assert len(chosen) >= 10
    assert all(a != b for a, b in itertools.pairwise(chosen))
    assert set(chosen[:5]) == {
        "joke_tell",
        "weather_tell",
        "selfie_take",
        "simon_says_play",
        "follower_follow",
    }


def test_nothing_chosen_is_explained(system: EmbeddedSystem, store: MotivatorStore) -> None:
    store.reset()
    for e in store.events("idle"):
        store.remove_event("idle", e.event)
    store.add_event("idle", "sulk", -0.1, -0.1, 0.0)
    controller, _, _ = start(system, store)
    controller.enter("idle")
    system.run_for(2.1)
    assert controller.events == []
    decision = controller.decisions[-1]
    assert decision["chosen"] is None
    assert "no event would raise the drives" in decision["reason"]
    assert decision["candidates"][0]["verdict"] == "no gain: R <= 0"


def test_keeps_last_decisions_in_memory_and_database(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, motivator = start(system, store, period=1.0, keep=3)
    controller.enter("idle")
    system.run_for(6.05)
    assert len(motivator.decisions) == 3
    assert list(motivator.decisions) == controller.decisions[-3:]
    assert store.decisions(3) == controller.decisions[-3:]


def test_behaviour_check_reports_and_leaves_out_bad_events(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    behaviour = Behaviour(
        initial="idle",
        states={
            "idle": StateSpec(
                "idle",
                "leaf",
                "cyborg_idle/idle",
                {"navigation_emotional": "idle", "aborted": "idle"},
            ),
            "music": StateSpec("music", "leaf", "cyborg_music/music", {"aborted": "idle"}),
        },
    )
    controller, _, motivator = start(system, store, behaviour=behaviour)
    problems = motivator.check_behaviour()
    assert "idle/music_play: 'music_play' is not a transition of 'idle'" in problems
    assert any(p.startswith("conversation/joke_tell: state 'conversation'") for p in problems)
    assert len(problems) == 6
    assert "left out" in caplog.text
    controller.enter("idle")
    system.run_for(2.1)
    assert controller.decisions[-1]["candidates_total"] == 1


def test_events_changed_on_disk_are_picked_up(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0)
    controller.enter("idle")
    system.run_for(1.05)
    with MotivatorStore(store.path) as other:
        other.add_event("idle", "dance", 0.3, 0.3, 0.3)
    system.run_for(1.0)
    assert controller.events[-1] == "dance"


def test_locked_database_does_not_stop_decisions(
    system: EmbeddedSystem, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    with MotivatorStore(tmp_path / "m.db", timeout=0.01) as store:
        controller, _, motivator = start(system, store, period=1.0)
        controller.enter("conversation")
        system.run_for(1.05)
        holder = sqlite3.connect(store.path)
        holder.execute("BEGIN EXCLUSIVE")
        system.run_for(2.0)
        assert len(controller.events) == 3
        assert "locked" in caplog.text
        holder.rollback()
        holder.close()
        system.run_for(1.0)
        saved = {e.id: e.saturation for e in store.events()}
        assert saved == {
            int(i): float(s)
            for i, s in zip(motivator.table.ids, motivator.table.saturations, strict=True)
        }


def test_nan_emotional_state_is_ignored(system: EmbeddedSystem, store: MotivatorStore) -> None:
    from cyborg.msgs.cyborg_controller import EmotionalState

    _, _, motivator = start(system, store)
    rogue = system.node("rogue").publisher("/cyborg_controller/emotional_state", EmotionalState)
    rogue.publish(EmotionalState("a", "b", float("nan"), 0.0, 0.0))
    system.run_for(0.1)
    assert motivator.pad == (0.0, 0.0, 0.0)


def test_an_event_the_controller_drops_earns_no_reward(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, takes_events=False)
    controller.enter("idle")
    system.run_for(20.0)
    assert controller.events  # it keeps choosing
    assert controller.feedback == []


def test_a_talking_user_holds_the_motivator_back(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=10.0)
    user = system.node("user").publisher("/text_from_speech", String)
    controller.enter("conversation")
    system.run_for(0.5)
    user.publish(String("hello there"))
    system.run_for(9.0)
    assert controller.events == []
    held = controller.decisions[-1]
    assert held["chosen"] is None and held["held_back"] in QUESTIONS
    assert held["reason"].startswith("held back: a user spoke")
    assert any(c["verdict"].startswith("would win") for c in held["candidates"])
    system.run_for(2.0)  # ten seconds of quiet: it acts again
    assert len(controller.events) == 1


def test_after_its_question_it_gives_the_user_time_to_answer(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, answer_wait=6.0)
    controller.takes_events = False  # this test plays the controller by hand
    controller.enter("conversation")
    system.run_until(lambda: bool(controller.events), 30)
    question = controller.events[-1]
    entered = {"joke_tell": "joke", "weather_tell": "weather"}.get(question, "selfie")
    controller.state_pub.publish(SystemState(question, "conversation", entered))
    system.run_for(3.0)  # the robot asks
    controller.state_pub.publish(SystemState("succeeded", entered, "conversation"))
    asked = len(controller.events)
    system.run_for(5.5)
    assert len(controller.events) == asked  # still waiting for an answer
    held = controller.decisions[-1]
    assert held["reason"].startswith(f"held back: {entered} ended")
    assert "to answer" in held["reason"]
    system.run_for(1.0)  # to 6.5 s: a decision due as a run ends is made in it (issue 32)
    assert len(controller.events) == asked + 1  # six seconds on: the next question
