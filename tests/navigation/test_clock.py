"""'What time is it?' and 'what day is it?' answered from the node's (simulated) clock."""

from __future__ import annotations

import datetime as dt
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.navigation.clock import spoken_date, spoken_time

from .harness import Harness

START = dt.datetime(2026, 12, 14, 15, 5)  # a Monday afternoon


@pytest.mark.parametrize(
    ("hour", "minute", "said"),
    [
        (15, 5, "3:05 in the afternoon"),
        (9, 0, "9 o'clock in the morning"),
        (12, 0, "noon"),
        (0, 0, "midnight"),
        (0, 30, "12:30 in the morning"),
        (19, 45, "7:45 in the evening"),
        (23, 10, "11:10 at night"),
    ],
)
def test_the_time_is_said_as_a_person_says_it(hour: int, minute: int, said: str) -> None:
    assert spoken_time(dt.datetime(2026, 12, 14, hour, minute)) == said


def test_the_day_is_said_with_its_name() -> None:
    assert spoken_date(START) == "Monday, 14 December"


@pytest.fixture
def h(tmp_path: Path) -> Iterator[Harness]:
    harness = Harness(tmp_path, start=START)
    yield harness
    harness.close()


def test_what_time_is_it_in_a_conversation(h: Harness) -> None:
    h.state("conversation", "conversation_detected")
    h.system.run_for(60)  # the clock is the node's: a minute later it says so
    h.say("excuse me, what time is it please?")
    assert h.rec.speech in (
        ["It is 3:06 in the afternoon."],
        ["It is 3:06 in the afternoon right now."],
    )
    assert h.rec.events == []


def test_what_day_is_it_in_a_conversation(h: Harness) -> None:
    h.state("conversation", "conversation_detected")
    h.say("what day is it today")
    assert h.rec.speech in (["Today is Monday, 14 December."], ["It is Monday, 14 December today."])


def test_asked_in_idle_it_is_answered_once_the_conversation_starts(h: Harness) -> None:
    h.state("idle")
    h.say("what time is it")
    assert h.rec.speech == []  # the conversation module takes the words as its cue
    h.state("conversation", "conversation_detected")
    assert len(h.rec.speech) == 1 and "3:05 in the afternoon" in h.rec.speech[0]


def test_the_operator_words_it(h: Harness) -> None:
    for sentence in h.db.sentences("time"):
        h.db.remove_sentence(sentence.id)
    h.db.add_sentence("My clock says TIME.", "time")
    h.state("conversation", "conversation_detected")
    h.say("what is the time")
    assert h.rec.speech == ["My clock says 3:05 in the afternoon."]


def test_other_sentences_are_not_taken_for_the_time(h: Harness) -> None:
    h.state("conversation", "conversation_detected")
    for text in ("how much time will it take", "i had a great time", "how are you today"):
        h.say(text)
    assert h.rec.speech == []
