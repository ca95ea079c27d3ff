"""End to end on simulated time: controller, emotion system, motivator and test modules.

From neutral, with an idle module that lowers the PAD while it is active, the
motivator starts activities by itself, and every event it sends has its
explanation on `/cyborg_motivator/decision`.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from cyborg.behaviour.model import Behaviour, StateSpec
from cyborg.controller.node import ControllerNode
from cyborg.emotion.node import EmotionSystem
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    StateMachineAction,
    StateMachineResult,
    Transition,
)
from cyborg.msgs.std_msgs import String
from cyborg.names import DECISION
from cyborg.node.actions import ServerGoal
from cyborg.node.api import MessageInfo, Node

QUESTIONS = {
    "joke_tell": "joke",
    "weather_tell": "weather",
    "selfie_take": "selfie",
    "simon_says_play": "simon_says",
    "follower_follow": "follower",
}


def leaf(name: str, action: str, transitions: dict[str, str]) -> StateSpec:
    return StateSpec(name, "leaf", action, {"aborted": "idle", **transitions})


def behaviour() -> Behaviour:
    states = [
        leaf(
            "idle",
            "cyborg_idle/idle",
            {
                "navigation_emotional": "navigation_planning",
                "music_play": "music",
                "conversation_detected": "conversation",
            },
        ),
        leaf(
            "navigation_planning",
            "cyborg_navigation/planning",
            {"navigation_start_wandering": "navigation_moving"},
        ),
        leaf(
            "navigation_moving",
            "cyborg_navigation/moving",
            {"navigation_wandering_completed": "idle", "succeeded": "idle"},
        ),
        leaf("music", "cyborg_music/music", {"succeeded": "idle"}),
        leaf("conversation", "cyborg_conversation/conversation", dict(QUESTIONS)),
        *(leaf(s, f"cyborg_{s}/{s}", {"succeeded": "idle"}) for s in QUESTIONS.values()),
    ]
    return Behaviour(initial="idle", states={s.name: s for s in states})


class ScenarioModules:
    """Idle lowers the mood; planning asks to wander; wandering cheers up until elated."""

    def __init__(self, system: EmbeddedSystem) -> None:
        self.idle = system.node("cyborg_idle")
        self.nav = system.node("cyborg_navigation")
        self.music = system.node("cyborg_music")
        self.emotion = "neutral"
        self.nav.subscribe("/cyborg_controller/emotional_state", EmotionalState, self._on_emotion)
        self.idle_feedback = self.idle.publisher(
            "/cyborg_controller/emotional_feedback", EmotionalFeedback
        )
        self.nav_feedback = self.nav.publisher(
            "/cyborg_controller/emotional_feedback", EmotionalFeedback
        )
        self.nav_events = self.nav.publisher("/cyborg_controller/register_event", String)
        self.idle.action_server("/cyborg_idle/idle", StateMachineAction, self.run_idle)
        self.nav.action_server("/cyborg_navigation/planning", StateMachineAction, self.plan)
        self.nav.action_server("/cyborg_navigation/moving", StateMachineAction, self.wander)
        self.music.action_server("/cyborg_music/music", StateMachineAction, self.play)

    def _on_emotion(self, msg: EmotionalState, info: MessageInfo) -> None:
        self.emotion = msg.to_emotional_state

    async def run_idle(self, goal: ServerGoal[Any, Any, Any]) -> None:
        while True:  # bored: until preempted
            await asyncio.sleep(1.0)
            self.idle_feedback.publish(EmotionalFeedback(-0.01, -0.02, 0.0))

    async def plan(self, goal: ServerGoal[Any, Any, Any]) -> None:
        await asyncio.sleep(0.5)
        self.nav_events.publish(String("navigation_start_wandering"))
        await asyncio.sleep(1e9)

    async def wander(self, goal: ServerGoal[Any, Any, Any]) -> None:
        while self.emotion != "elated":
            await asyncio.sleep(1.0)
            self.nav_feedback.publish(EmotionalFeedback(0.04, 0.03, 0.02))
        self.nav_events.publish(String("navigation_wandering_completed"))
        await asyncio.sleep(1e9)

    async def play(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult:
        await asyncio.sleep(5.0)
        return StateMachineResult("succeeded", "played")


class Observer:
    def __init__(self, node: Node) -> None:
        self.decisions: list[dict[str, Any]] = []
        self.transitions: list[Transition] = []
        node.subscribe(DECISION, String, self._on_decision)
        node.subscribe("/cyborg_controller/transition", Transition, self._on_transition)

    def _on_decision(self, msg: String, info: MessageInfo) -> None:
        self.decisions.append(json.loads(msg.data))

    def _on_transition(self, msg: Transition, info: MessageInfo) -> None:
        self.transitions.append(msg)

    def motivated(self) -> list[Transition]:
        return [t for t in self.transitions if t.sender == "/cyborg_motivator"]


@pytest.fixture
def rig(tmp_path: Path) -> Iterator[tuple[EmbeddedSystem, Observer, EmotionSystem, Motivator]]:
    with EmbeddedSystem(seed=7) as system, MotivatorStore(tmp_path / "m.db") as store:
        spec = behaviour()
        observer = Observer(system.node("observer"))
        ScenarioModules(system)
        emotion = EmotionSystem(system.node("cyborg_emotion"))
        motivator = Motivator(system.node("cyborg_motivator"), store, behaviour=spec)
        ControllerNode(system.node("cyborg_controller"), spec).start()
        yield system, observer, emotion, motivator


def test_motivator_starts_an_activity_from_neutral_within_bounded_time(rig) -> None:
    system, observer, emotion, motivator = rig
    assert motivator.check_behaviour() == []
    system.run_for(0.1)
    assert emotion.emotion == "neutral"
    assert system.run_until(lambda: bool(observer.motivated()), timeout=10.0)
    first = observer.motivated()[0]
    assert first.from_states == ("idle",) and first.event == "navigation_emotional"
    explained = [d for d in observer.decisions if d["chosen"] == first.event]
    assert explained and explained[0]["state"] == "idle"
    assert explained[0]["candidates"][0]["verdict"] == "chosen"
    assert explained[0]["stamp"] <= first.stamp


def test_motivator_keeps_the_robot_busy_and_explains_every_choice(rig) -> None:
    system, observer, emotion, _ = rig
    system.run_for(300.0)
    motivated = observer.motivated()
    events = [t.event for t in motivated]
    assert events.count("navigation_emotional") >= 2
    assert "music_play" in events
    # wandering ran until elated and came back to idle by the module's event
    assert any(t.event == "navigation_wandering_completed" for t in observer.transitions)
    chosen = [d for d in observer.decisions if d["chosen"]]
    for transition in motivated:
        match = [
            d
            for d in chosen
            if d["chosen"] == transition.event
            and d["stamp"] <= transition.stamp
            and transition.stamp - d["stamp"] < 0.5
        ]
        assert match, f"no explanation for {transition.event} at {transition.stamp}"
        assert match[-1]["state"] == "idle" and match[-1]["reason"]
    # and the idle module did lower the mood between activities
    assert any(h.cause == "feedback" and h.pad.arousal < 0 for h in emotion.history)
