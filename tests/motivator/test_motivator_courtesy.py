"""The motivator does not nag (issue 28): answered offers weigh rewards, cool-downs,
no question over the robot's own words, a stay after a trip. The real node and
emotion system on the embedded middleware, a fake controller."""

from __future__ import annotations

import pytest

from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.courtesy import (
    AFTER_SPEAKING,
    COOL_DOWN,
    IGNORED_FACTOR,
    JUST_ASKED,
    MEMORY,
    STAY,
    Courtesy,
)
from cyborg.motivator.defaults import DEFAULT_EVENTS
from cyborg.motivator.store import MotivatorStore
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.names import SPEAKING, SPOKEN
from tests.motivator.test_motivator_node import FakeController, start

STATE_OF = {
    "joke_tell": "joke",
    "weather_tell": "weather",
    "selfie_take": "selfie",
    "simon_says_play": "simon_says",
    "follower_follow": "follower",
}


def _say(system: EmbeddedSystem, text: str) -> None:
    system.node("user").publisher("/text_from_speech", String).publish(String(text))


def _offer_answered(
    system: EmbeddedSystem, store: MotivatorStore, answer: str
) -> tuple[FakeController, str]:
    """A question chosen at 1 s and entered; the visitor answers; it ends at 3 s."""
    controller, _, motivator = start(system, store, period=1.0, user_quiet=0.0, answer_wait=0.0)
    motivator.courtesy.cool_down = 0.0
    controller.takes_events = False
    controller.enter("conversation")
    system.run_for(1.05)
    [question] = controller.events
    controller.state_pub.publish(SystemState(question, "conversation", STATE_OF[question]))
    system.run_for(1.0)
    _say(system, answer)
    system.run_for(0.9)
    controller.state_pub.publish(SystemState("succeeded", STATE_OF[question], "conversation"))
    system.run_for(1.2)
    return controller, question


@pytest.mark.parametrize(
    ("answer", "factor"),
    [("no thanks", 0.3), ("yes please", 1.5), ("what is your name", IGNORED_FACTOR)],
)
def test_an_answered_offer_weighs_its_reward_and_the_explanation_says_why(
    system: EmbeddedSystem, store: MotivatorStore, answer: str, factor: float
) -> None:
    controller, question = _offer_answered(system, store, answer)
    decision = controller.decisions[-1]
    factor *= JUST_ASKED  # it is also the last question asked
    assert decision["visitor"][question]["factor"] == pytest.approx(factor, abs=0.01)
    assert "the last question asked" in decision["visitor"][question]["why"]
    assert "the visitor" in decision["visitor"][question]["why"]
    base = next(e.reward for e in DEFAULT_EVENTS if e.event == question)
    weighed = next(c["reward"] for c in decision["candidates"] if c["event"] == question)
    assert weighed == pytest.approx([factor * v for v in base], abs=2e-4)


def test_a_stop_cools_the_motivator_down_for_exactly_cool_down_seconds(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=0.0)
    controller.enter("conversation")
    _say(system, "stop")
    system.run_for(COOL_DOWN - 0.95)
    assert controller.events == []
    assert "the visitor said 'stop'" in controller.decisions[-1]["reason"]
    system.run_for(1.0)
    assert len(controller.events) == 1


def test_no_question_while_the_robot_speaks_nor_soon_after(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=0.0)
    robot = system.node("cyborg_text_to_speech")
    controller.enter("conversation")
    robot.publisher(SPEAKING, String).publish(String("a long sentence"))
    system.run_for(5.5)
    assert controller.events == []
    assert "still speaking" in controller.decisions[-1]["reason"]
    robot.publisher(SPOKEN, String).publish(String("a long sentence"))  # at 5.5 s
    system.run_for(AFTER_SPEAKING - 0.05)  # the last decision N - 0.5 s after it
    assert controller.events == []
    assert "a question waits 8 s after" in controller.decisions[-1]["reason"]
    system.run_for(1.0)  # N + 0.5 s after it
    assert len(controller.events) == 1


def test_after_a_trip_the_robot_stays_with_its_visitor(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=0.0)
    controller.state = "idle"
    controller.state_pub.publish(SystemState("succeeded", "navigation_talking", "idle"))
    system.run_for(STAY - 0.95)
    assert controller.events == []
    assert "stays 20 s with its visitor" in controller.decisions[-1]["reason"]
    system.run_for(1.0)
    assert len(controller.events) == 1


def test_the_default_questions_are_chosen_for_their_rewards_not_by_a_coin(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=0.0)
    controller.enter("conversation")
    system.run_for(1.05)
    first = controller.decisions[-1]
    assert first["chosen"] is not None
    assert first["tie_break"] == "" and "tie" not in first["reason"]


@pytest.mark.parametrize("asked_in", ["conversation", "idle"])  # idle: also kept on a trip
def test_a_question_the_visitor_asked_for_saturates_as_if_chosen(
    system: EmbeddedSystem, store: MotivatorStore, asked_in: str
) -> None:
    controller, _, motivator = start(system, store, period=1.0, user_quiet=0.0)
    controller.takes_events = False
    controller.enter(asked_in)
    controller.state_pub.publish(SystemState("joke_tell", asked_in, "joke"))  # asked for
    system.run_for(0.5)
    saturation = dict(zip(motivator.table.names, motivator.table.saturations, strict=True))
    assert saturation["joke_tell"] == pytest.approx(0.33)
    assert saturation["weather_tell"] == 0.0
    on_disk = {e.event: e.saturation for e in store.events("conversation")}
    assert on_disk["joke_tell"] == pytest.approx(0.33)  # saved, not only in memory
    # and it is the last question asked: its reward is halved, so it is not offered next
    factor, why = motivator.courtesy.weights(system.clock.now())["joke_tell"]
    assert factor == pytest.approx(JUST_ASKED) and "last question asked" in why


def test_a_weight_fades_back_to_one_so_the_offer_ignored_longest_ago_comes_first() -> None:
    courtesy = Courtesy()
    courtesy.offer_ended("joke_tell", started=0.0, now=10.0)
    courtesy.offer_ended("weather_tell", started=20.0, now=40.0)
    weights = courtesy.weights(100.0)
    assert weights["joke_tell"][0] == pytest.approx(
        IGNORED_FACTOR + (1 - IGNORED_FACTOR) * 90 / MEMORY, abs=1e-4
    )
    assert weights["weather_tell"][0] == pytest.approx(  # and it was asked last
        (IGNORED_FACTOR + (1 - IGNORED_FACTOR) * 60 / MEMORY) * JUST_ASKED, abs=1e-4
    )
    assert "joke_tell" not in courtesy.weights(10.0 + MEMORY)
