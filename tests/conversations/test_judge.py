"""The judge on hand-made records (one piece alone): what counts as a reply, a direction, a
distance, the fallback, staying and reaching. The runs themselves are in test_runner.py."""

from __future__ import annotations

from typing import Any

import pytest

from cyborg.bench.conversation_judge import Judge, first_direction, is_fallback, sector
from cyborg.bench.conversation_set import Conversation, Line
from cyborg.errors import CyborgError
from cyborg.modules.self_talk import LINES
from cyborg.navigation.models import Location

PLACES = [
    Location(1, "desk", 0.0, 0.0),
    Location(2, "cafeteria", 0.0, 20.0, aliases=("canteen",)),
    Location(3, "el6", 20.0, 0.0, aliases=("el 6",)),
]
"""The robot at the desk facing +y (yaw 90): the cafeteria 20 m ahead, el6 20 m right."""


def conversation(*lines: Line, **outcome: Any) -> Conversation:
    return Conversation("c", "t", tuple(lines), outcome, "test")


def records(*extra: dict[str, Any]) -> list[dict[str, Any]]:
    base = [
        {
            "t": 0.0,
            "time": "2026-12-14T09:00:00",
            "kind": "state",
            "event": "",
            "from_state": "",
            "to_state": "idle",
            "sender": "cyborg_controller",
        },
        {"t": 0.1, "time": "2026-12-14T09:00:00", "kind": "pose", "x": 0.0, "y": 0.0, "yaw": 90.0},
    ]
    return sorted(base + list(extra), key=lambda r: r["t"])


def heard(t: float, text: str) -> dict[str, Any]:
    return {
        "t": t,
        "time": "2026-12-14T09:00:01",
        "kind": "heard",
        "text": text,
        "state": "conversation",
    }


def say(t: float, text: str, state: str = "conversation") -> dict[str, Any]:
    return {"t": t, "time": "2026-12-14T09:00:01", "kind": "say", "text": text, "state": state}


def judge(c: Conversation, recs: list[dict[str, Any]]) -> dict[str, bool]:
    verdict = Judge(PLACES, lambda a, b: 26.0).judge(c, recs)
    return {check.what: check.passed for check in verdict.checks}


def test_a_reply_within_two_seconds_answers_and_a_later_one_does_not() -> None:
    c = conversation(Line("hello", True), Line("are you there", True))
    result = judge(
        c,
        records(heard(1, "hello"), say(2.9, "Hi!"), heard(10, "are you there"), say(12.5, "Yes.")),
    )
    assert result['"hello" answered within 2 s']
    assert not result['"are you there" answered within 2 s']


def test_a_question_the_motivator_starts_after_the_line_is_no_reply() -> None:
    motivated = {
        "t": 1.5,
        "time": "",
        "kind": "state",
        "event": "joke_tell",
        "from_state": "conversation",
        "to_state": "joke",
        "sender": "cyborg_motivator",
    }
    c = conversation(Line("hmm", True), Line("ok", True))
    recs = records(
        heard(1, "hmm"),
        motivated,
        say(1.6, "Would you like to hear a joke?", "joke"),
        heard(9, "ok"),
        say(9.5, "Okay."),
    )
    assert not judge(c, recs)['"hmm" answered within 2 s']


@pytest.mark.parametrize(
    ("text", "passed"),
    [
        ("The cafeteria is about 20 metres straight ahead.", True),
        ("The canteen is 24 m in front of you, past the lifts.", True),
        ("The cafeteria is 20 metres to your left.", False),
        ("The cafeteria is ahead.", False),  # no distance
        ("The cafeteria is 60 m ahead.", False),  # too far for a 26 m route
    ],
)
def test_direction_and_distance_are_judged_against_the_map(text: str, passed: bool) -> None:
    c = conversation(
        Line("where is the cafeteria", True, {"direction": "cafeteria", "names": "cafeteria"}),
        Line("thanks", True),
    )
    result = judge(
        c,
        records(
            heard(1, "where is the cafeteria"),
            say(1.2, text),
            heard(8, "thanks"),
            say(8.2, "You are welcome!"),
        ),
    )
    both = (
        result['"where is the cafeteria" direction of cafeteria']
        and result['"where is the cafeteria" distance to cafeteria']
    )
    assert both is passed
    assert result['"where is the cafeteria" names cafeteria']


def test_el6_is_on_the_right_of_a_robot_facing_north() -> None:
    c = conversation(Line("where is el6", True, {"direction": "el6"}), Line("ok", True))
    good = judge(c, records(heard(1, "where is el6"), say(1.1, "El 6 is 20 m to your right.")))
    bad = judge(c, records(heard(1, "where is el6"), say(1.1, "El 6 is 20 m behind you.")))
    assert good['"where is el6" direction of el6'] and not bad['"where is el6" direction of el6']


def test_sectors_and_their_borders() -> None:
    assert sector(0) == {"ahead"}
    assert sector(90) == {"left"}
    assert sector(-90) == {"right"}
    assert sector(180) == {"behind"}
    assert sector(50) == {"ahead", "left"}  # near the 45 degree border both count
    assert sector(-140) == {"right", "behind"}


def test_first_direction_ignores_all_right_and_right_now() -> None:
    assert first_direction("All right, right now it is on your left.") == "left"
    assert first_direction("Turn right after the lift.") == "right"
    assert first_direction("Nothing to see.") is None


def test_the_fallback_is_recognised_and_fails_a_line_that_expects_better() -> None:
    assert is_fallback(
        "Sorry, I did not get that. I can show you the way. Ask me what else I can do."
    )
    assert not is_fallback("Hello! How can I help you?")
    c = conversation(Line("how old are you", True), Line("purple monkey", True, {"fallback": "ok"}))
    recs = records(
        heard(1, "how old are you"),
        say(1.2, "Sorry, I did not get that."),
        heard(6, "purple monkey"),
        say(6.1, "Sorry, I did not get that."),
    )
    result = judge(c, recs)
    assert not result['"how old are you" not the fallback']
    assert '"purple monkey" not the fallback' not in result


def test_every_short_fallback_frame_is_recognised_and_the_abilities_answer_is_not() -> None:
    for frame in LINES["fallback"]:
        assert is_fallback(frame.replace("ABILITY", "play some music")), frame
    assert not is_fallback("I can tell you where a place is or play some music. Just ask!")
    assert not is_fallback("I can show you the way to el6, it is about 30 metres away.")


def test_reaching_staying_and_never_reaching() -> None:
    arrive = {
        "t": 30.0,
        "time": "",
        "kind": "state",
        "event": "succeeded",
        "from_state": "navigation_moving",
        "to_state": "navigation_talking",
        "sender": "cyborg_controller",
    }
    trip = [
        {"t": float(t), "time": "", "kind": "pose", "x": 0.0, "y": t * 20 / 30, "yaw": 90.0}
        for t in range(1, 31)
    ]
    c = conversation(
        Line("a", True),
        Line("b", True),
        reaches="cafeteria",
        never_reaches="el6",
        stays_after_arrival=10,
    )
    stayed = judge(c, records(*trip, arrive))
    assert (
        stayed["reaches cafeteria"]
        and stayed["never reaches el6"]
        and stayed["stays 10 s after arriving"]
    )
    left = judge(
        c,
        records(
            *trip,
            arrive,
            {"t": 33.0, "time": "", "kind": "pose", "x": 0.0, "y": 17.0, "yaw": -90.0},
        ),
    )
    assert not left["stays 10 s after arriving"]


def test_the_clock_and_the_day() -> None:
    c = conversation(
        Line("what time is it", True, {"says_time": True}),
        Line("what day is it", True, {"says_day": True}),
    )
    recs = records(
        heard(1, "what time is it"),
        say(1.1, "It is 9:00 in the morning."),
        heard(5, "what day is it"),
        say(5.1, "Today is Monday."),
    )
    result = judge(c, recs)
    assert (
        result['"what time is it" tells the time 09:00']
        and result['"what day is it" tells the day monday']
    )
    wrong = records(
        heard(1, "what time is it"),
        say(1.1, "It is 10:30."),
        heard(5, "what day is it"),
        say(5.1, "It is Friday."),
    )
    result = judge(c, wrong)
    assert (
        not result['"what time is it" tells the time 09:00']
        and not result['"what day is it" tells the day monday']
    )


@pytest.mark.parametrize(
    ("reply", "passed"),
    [
        ("It is nine o'clock.", True),
        ("It's 9 am.", True),
        ("It is 09:01.", True),
        ("It is 9:30.", False),
    ],
)
def test_the_time_said_in_words_or_digits(reply: str, passed: bool) -> None:
    c = conversation(Line("what time is it", True, {"says_time": True}), Line("ok", True))
    result = judge(c, records(heard(1, "what time is it"), say(1.1, reply)))
    assert result['"what time is it" tells the time 09:00'] is passed


def test_lines_are_matched_to_what_was_heard_by_their_text() -> None:
    c = conversation(Line("hello", True), Line("where is el6", True))
    other = {"t": 0.5, "time": "", "kind": "heard", "text": "(someone else)", "state": "idle"}
    recs = records(
        other, heard(1, "hello"), say(1.1, "Hi!"), heard(5, "where is el6"), say(5.2, "Right.")
    )
    verdict = Judge(PLACES).judge(c, recs)
    assert [t.t for t in verdict.turns] == [1, 5] and verdict.turns[0].answered
    missing = Judge(PLACES).judge(conversation(Line("never said", True)), recs)
    assert not missing.passed and missing.failures() == ['"never said" heard: never heard']


def test_a_label_naming_no_place_is_a_clear_error() -> None:
    c = conversation(Line("where is the library", True, {"direction": "library"}), Line("ok", True))
    with pytest.raises(CyborgError, match="'library', not in the places database"):
        Judge(PLACES).judge(c, records(heard(1, "where is the library"), say(1.1, "Hm.")))
