"""Small talk on a trip, as a pure reading: which lines get which reply."""

from __future__ import annotations

import random

import pytest

from cyborg.modules.self_talk import Situation
from cyborg.modules.understanding import default_understander
from cyborg.navigation.trip_chat import LATER, TripReply, reply_on_the_way

MOOD = Situation("navigation_moving", pad=(0.4, 0.2, 0.0), emotion="elated")


def _reply(text: str) -> TripReply | None:
    return reply_on_the_way(default_understander().parse(text), MOOD, random.Random(0))


@pytest.mark.parametrize(
    ("text", "purpose"),
    [
        ("what is your name?", "name"),
        ("how old are you", "age"),
        ("thanks a lot", "thanks"),
        ("hello there", "trip_hello"),
        ("what can you do?", "trip_abilities"),
        ("you are wonderful", "pleased"),
        ("you are useless and stupid", "hurt"),
    ],
)
def test_small_talk_gets_a_sentence_of_its_purpose(text: str, purpose: str) -> None:
    assert _reply(text) == TripReply(purpose)


@pytest.mark.parametrize(
    ("text", "event"),
    [
        ("tell me a joke", "joke_tell"),
        ("play some music", "music_play"),
        ("let's play simon says", "simon_says_play"),
    ],
)
def test_a_request_is_promised_and_kept_for_the_arrival(text: str, event: str) -> None:
    assert _reply(text) == TripReply(LATER, request=event)


def test_how_it_feels_is_its_emotion_and_pad_point() -> None:
    reply = _reply("how are you?")
    assert reply is not None and reply.purpose is None and reply.request is None
    assert "elated" in reply.text and "cheerful" in reply.text, reply.text


@pytest.mark.parametrize(
    "text", ["where is the cafeteria", "take me to el6", "the door is over there", "hmm"]
)
def test_places_and_plain_remarks_get_no_small_talk(text: str) -> None:
    assert _reply(text) is None
