"""The emotion system node on the embedded middleware."""

from __future__ import annotations

import logging
import math
from collections.abc import Iterator
from dataclasses import replace

import pytest

from cyborg.emotion.node import EmotionSystem
from cyborg.emotion.table import default_config
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    EmotionalStateService,
    EmotionalStateServiceRequest,
)
from cyborg.msgs.std_msgs import Bool, String
from cyborg.names import (
    EMOTIONAL_CONTROLLER,
    EMOTIONAL_CONTROLLER_STATUS,
    EMOTIONAL_FEEDBACK,
    EMOTIONAL_STATE,
    GET_EMOTIONAL_STATE,
    SET_EMOTIONAL_STATE,
    SET_EMOTIONAL_VALUES,
)
from cyborg.node.api import MessageInfo


@pytest.fixture
def system() -> Iterator[EmbeddedSystem]:
    with EmbeddedSystem(seed=1) as sys_:
        yield sys_


class Probe:
    """A module that sends feedback and records the emotional state it is told."""

    def __init__(self, system: EmbeddedSystem) -> None:
        self.node = system.node("probe")
        self.states: list[EmotionalState] = []
        self.status: list[bool] = []
        self.node.subscribe(EMOTIONAL_STATE, EmotionalState, self._on_state)
        self.node.subscribe(EMOTIONAL_CONTROLLER_STATUS, Bool, self._on_status)
        self.feedback = self.node.publisher(EMOTIONAL_FEEDBACK, EmotionalFeedback)
        self.set_state = self.node.publisher(SET_EMOTIONAL_STATE, String)
        self.set_values = self.node.publisher(SET_EMOTIONAL_VALUES, EmotionalFeedback)
        self.switch = self.node.publisher(EMOTIONAL_CONTROLLER, String)

    def _on_state(self, msg: EmotionalState, info: MessageInfo) -> None:
        self.states.append(msg)

    def _on_status(self, msg: Bool, info: MessageInfo) -> None:
        self.status.append(msg.data)


def start(system: EmbeddedSystem, **kwargs: object) -> tuple[EmotionSystem, Probe]:
    emotion = EmotionSystem(system.node("cyborg_emotion"), **kwargs)  # type: ignore[arg-type]
    probe = Probe(system)
    system.run_for(0.1)
    return emotion, probe


def test_starts_neutral_and_latches_state_and_status(system: EmbeddedSystem) -> None:
    _, probe = start(system)
    assert [s.to_emotional_state for s in probe.states] == ["neutral"]
    assert probe.status == [True]


def test_no_feedback_no_change(system: EmbeddedSystem) -> None:
    emotion, probe = start(system)
    emotion.set_values((0.3, -0.2, 0.1))
    system.run_for(0.1)
    before, published = emotion.pad, len(probe.states)
    system.run_for(600.0)
    assert emotion.pad == before
    assert len(probe.states) == published


def test_feedback_updates_and_publishes_every_time(system: EmbeddedSystem) -> None:
    emotion, probe = start(system)
    for _ in range(3):
        probe.feedback.publish(EmotionalFeedback(0.0, -0.1, 0.0))
    system.run_for(0.1)
    assert len(probe.states) == 4
    assert emotion.pad.arousal < -0.2
    last = probe.states[-1]
    assert last.current_arousal == pytest.approx(emotion.pad.arousal, abs=1e-6)
    assert [h.cause for h in emotion.history] == ["start", "feedback", "feedback", "feedback"]


def test_from_and_to_emotion_follow_the_label(system: EmbeddedSystem) -> None:
    emotion, probe = start(system)
    elated = default_config().prototype("elated")
    probe.set_values.publish(EmotionalFeedback(*elated.as_tuple()))
    system.run_for(0.1)
    probe.feedback.publish(EmotionalFeedback(-1.0, -1.0, -1.0))
    system.run_for(0.1)
    first, second = probe.states[-2], probe.states[-1]
    assert (first.from_emotional_state, first.to_emotional_state) == ("neutral", "elated")
    assert second.from_emotional_state == "elated"
    assert second.to_emotional_state == emotion.emotion != "elated"


def test_service_answers_current_state(system: EmbeddedSystem) -> None:
    emotion, probe = start(system)
    emotion.set_emotion("curious")
    reply = system.run(
        probe.node.call(GET_EMOTIONAL_STATE, EmotionalStateService, EmotionalStateServiceRequest())
    )
    assert reply.emotional_state == "curious"
    assert reply.current_arousal == pytest.approx(0.62, abs=1e-6)


def test_set_by_name_sets_the_prototype(system: EmbeddedSystem) -> None:
    emotion, probe = start(system)
    probe.set_state.publish(String("Bored"))
    system.run_for(0.1)
    assert emotion.emotion == "bored"
    assert emotion.pad == default_config().prototype("bored")
    probe.set_state.publish(String("neutral"))
    system.run_for(0.1)
    assert emotion.pad.as_tuple() == (0.0, 0.0, 0.0)


def test_unknown_name_is_refused_and_logged(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    emotion, probe = start(system)
    probe.set_state.publish(String("grumpy"))
    system.run_for(0.1)
    assert emotion.emotion == "neutral" and emotion.rejected == 1
    assert "unknown emotion 'grumpy'" in caplog.text


@pytest.mark.parametrize("bad", [math.nan, math.inf, 1e39, 50.0])
def test_nan_and_absurd_feedback_never_stored(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture, bad: float
) -> None:
    emotion, probe = start(system)
    probe.feedback.publish(EmotionalFeedback(0.1, bad, 0.0))
    probe.set_values.publish(EmotionalFeedback(bad, 0.0, 0.0))
    system.run_for(0.1)
    assert emotion.pad.as_tuple() == (0.0, 0.0, 0.0)
    assert emotion.rejected == 2
    assert len(probe.states) == 1
    assert "refused" in caplog.text
    # and the system goes on working
    probe.feedback.publish(EmotionalFeedback(0.1, 0.0, 0.0))
    system.run_for(0.1)
    assert emotion.pad.pleasure == pytest.approx(0.1)


def test_off_ignores_feedback_on_accepts_it_again(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    emotion, probe = start(system)
    probe.switch.publish(String("off"))
    system.run_for(0.1)
    probe.feedback.publish(EmotionalFeedback(0.5, 0.5, 0.5))
    system.run_for(0.1)
    assert probe.status == [True, False]
    assert emotion.pad.as_tuple() == (0.0, 0.0, 0.0) and emotion.ignored == 1
    assert "ignored" in caplog.text
    probe.switch.publish(String("on"))
    probe.feedback.publish(EmotionalFeedback(0.5, 0.0, 0.0))
    system.run_for(0.1)
    assert probe.status[-1] is True
    assert emotion.pad.pleasure == pytest.approx(0.5)


def test_late_subscriber_gets_latched_state(system: EmbeddedSystem) -> None:
    emotion, _ = start(system)
    emotion.set_emotion("loved")
    late = Probe(system)
    system.run_for(0.1)
    assert late.states[-1].to_emotional_state == "loved"
    assert late.status == [True]


def test_time_decay_is_off_by_default_and_works_when_configured(system: EmbeddedSystem) -> None:
    assert default_config().time_decay_period is None
    config = replace(default_config(), time_decay_period=1.0)
    emotion, _ = start(system, config=config)
    emotion.set_values((1.0, 0.0, -1.0))
    system.run_for(6.05)
    assert emotion.pad.pleasure <= 0.5 < model_after(5)
    assert emotion.pad.dominance == -emotion.pad.pleasure
    assert [h.cause for h in emotion.history].count("decay") == 6


def model_after(steps: int) -> float:
    value = 1.0
    for _ in range(steps):
        value -= 0.15 * value * abs(value)
    return value


def test_history_is_bounded(system: EmbeddedSystem) -> None:
    emotion, _ = start(system, config=replace(default_config(), history_size=5))
    for _ in range(20):
        emotion.apply_feedback((0.01, 0.0, 0.0))
    assert len(emotion.history) == 5
    assert emotion.history[-1].pad == emotion.pad
