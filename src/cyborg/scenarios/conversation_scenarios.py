"""The conversation scenarios: the robot talks about itself, hears a request as
the answer to its offer, cools down after "stop", and stays with its visitor after a
trip. Scripts and checks use only the `ScenarioHandle`, so each runs embedded, over
ROS 1 and over ROS 2 (`cyborg scenario NAME --ros`, `--ros2`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from cyborg.modules.questions import QUESTIONS
from cyborg.modules.self_talk import FALLBACK_WORDS
from cyborg.motivator.courtesy import COOL_DOWN, STAY
from cyborg.scenarios.checks import Check, Step, said
from cyborg.scenarios.handle import ScenarioHandle
from cyborg.scenarios.steps import say_in, wait_for

if TYPE_CHECKING:
    from cyborg.scenarios.definitions import Scenario


def _reply(handle: ScenarioHandle, text: str, mark: str, within: float = 5.0) -> None:
    """Say `text` (marked `mark`) and wait for the robot's next sentence."""
    since = len(handle.utterances)
    handle.mark(mark)
    handle.say(text)
    handle.run_until(lambda: len(handle.utterances) > since, within)
    handle.run_for(2.0)


def _reply_to(handle: ScenarioHandle, mark: str) -> str:
    """The first sentence the robot began after the line marked `mark` ('' if none)."""
    at = handle.marked(mark)
    return next((u.text for u in handle.utterances if at is not None and u.stamp >= at), "")


def script_about_itself(handle: ScenarioHandle) -> None:
    """'What are you doing?', 'how are you feeling?', an odd sentence."""
    if not say_in(handle, "Hello", ("idle",), "conversation_detected"):
        return
    handle.run_for(3.0)
    _reply(handle, "what are you doing right now", "doing")
    _reply(handle, "how are you feeling", "feeling")
    _reply(handle, "purple monkey dishwasher", "odd")


def _short_fallback(handle: ScenarioHandle) -> bool:
    reply = _reply_to(handle, "odd")
    return bool(reply) and len(reply.split()) <= FALLBACK_WORDS and " can" in f" {reply}"


def script_offer_request(handle: ScenarioHandle) -> None:
    """'Tell me a joke' said in answer to 'Would you like to hear a joke?'."""
    if not say_in(handle, "Hello", ("idle",), "conversation_detected"):
        return
    handle.run_for(3.0)
    since = len(handle.utterances)
    handle.send_event("joke_tell")
    if not handle.wait_said("hear a joke", 15, since=since):
        return
    handle.say("tell me a joke")
    wait_for(handle, "succeeded", "conversation", 40)


ARRIVAL_SLACK = 1.0
"""Seconds an utterance may be recorded before the state change that led to it."""


def _joke_after_request(handle: ScenarioHandle) -> bool:
    """The question, then a joke in the same visit of the joke state (the request was
    its answer, not a new request that started the state again).

    Which words belong to the visit is read two ways, and either will do: by the state the
    recorder had when each utterance arrived, or by the times of the transitions into and
    out of the visit. Over ROS 2 the first words arrived before their state change (they
    travel on another topic from another process), which defeats the first; over ROS 1 the
    second failed once in CI (the transitions carry the controller's stamps, the utterances
    the recorder's time of arrival). Neither lets through a second visit or a visit
    without a joke."""
    visits = [t for t in handle.transitions if t.to_state == "joke"]
    if len(visits) != 1:
        return False

    def question_then_joke(told: list[str]) -> bool:
        return len(told) >= 2 and "hear a joke" in told[0] and not told[-1].endswith("?")

    by_state = [u.text for u in handle.utterances if u.state == "joke"]
    start = visits[0].stamp
    end = next(
        (t.stamp for t in handle.transitions if t.from_state == "joke" and t.stamp >= start),
        handle.now(),
    )
    by_time = [u.text for u in handle.utterances if start - ARRIVAL_SLACK <= u.stamp <= end]
    return question_then_joke(by_state) or question_then_joke(by_time)


def script_cool_down(handle: ScenarioHandle) -> None:
    """'Stop' in a conversation, then silence."""
    if not say_in(handle, "Hello", ("idle",), "conversation_detected"):
        return
    handle.run_for(3.0)
    handle.mark("stop")
    handle.say("stop")
    handle.run_for(COOL_DOWN - 1.0)


def _no_question_in_cool_down(handle: ScenarioHandle) -> bool:
    at = handle.marked("stop")
    return at is not None and not any(
        t.stamp > at and t.from_state == "conversation" and t.to_state in QUESTIONS
        for t in handle.transitions
    )


def script_stay(handle: ScenarioHandle) -> None:
    """'Take me to the cafeteria', the arrival, then the visitor stands there."""
    if not say_in(handle, "take me to the cafeteria", ("idle",), "navigation_command"):
        return
    seen = len(handle.transitions)
    if not wait_for(handle, "succeeded", "navigation_talking", 400, since=seen):
        return
    if not wait_for(handle, "succeeded", "idle", 60, since=seen):  # often the same instant
        return
    handle.mark("arrived")
    handle.run_for(STAY + 15.0)


def _stays_with_visitor(handle: ScenarioHandle) -> bool:
    at = handle.marked("arrived")
    if at is None:
        return False
    later = [t for t in handle.transitions if t.stamp > at + 0.5]
    moved = [p for p in handle.poses if at + 1.0 < p.stamp < at + STAY]
    return (not later or later[0].stamp - at >= STAY - 0.5) and not moved


def _said_after(mark: str, *fragments: str) -> Check:
    def check(handle: ScenarioHandle) -> bool:
        reply = _reply_to(handle, mark)
        return all(f in reply for f in fragments)

    return Check(f"the reply to the line marked {mark!r} says {' and '.join(fragments)}", check)


GREETED: list[Step] = [("idle", "conversation_detected", "conversation")]


def conversation_scenarios() -> dict[str, Scenario]:
    """The scenarios by name (`cyborg.scenarios.definitions` adds them to `SCENARIOS`;
    a function, so that either module may be imported first)."""
    from cyborg.scenarios.definitions import Scenario

    return {
        "ABOUT_ITSELF": Scenario(
            "ABOUT_ITSELF",
            "the robot says what it is doing and why, how it feels, and answers briefly",
            script_about_itself,
            GREETED,
            [
                _said_after("doing", "I am talking with you", "because you spoke to me"),
                _said_after("feeling", "feel"),
                Check(
                    f"an odd sentence gets at most {FALLBACK_WORDS} words naming an ability",
                    _short_fallback,
                ),
            ],
        ),
        "OFFER_REQUEST": Scenario(
            "OFFER_REQUEST",
            "'tell me a joke' in answer to the joke offer counts as yes: a joke is told",
            script_offer_request,
            [
                *GREETED,
                ("conversation", "joke_tell", "joke"),
                ("joke", "succeeded", "conversation"),
            ],
            [
                Check(
                    "the question, then a joke, in one visit of the joke state", _joke_after_request
                )
            ],
        ),
        "COOL_DOWN": Scenario(
            "COOL_DOWN",
            f"after 'stop' the robot says so and asks no question for {COOL_DOWN:g} s",
            script_cool_down,
            [*GREETED, ("conversation", "stop", "conversation")],
            [
                Check("it says that it stopped", said("i have stopped")),
                Check(f"no question for {COOL_DOWN:g} s after the stop", _no_question_in_cool_down),
            ],
        ),
        "STAY": Scenario(
            "STAY",
            f"after a trip the robot stays {STAY:g} s with its visitor before it moves on",
            script_stay,
            [
                ("navigation_moving", "succeeded", "navigation_talking"),
                ("navigation_talking", "succeeded", "idle"),
            ],
            [
                Check(
                    f"no state change and no move for {STAY:g} s after arriving",
                    _stays_with_visitor,
                )
            ],
        ),
    }
