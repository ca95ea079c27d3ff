"""The answers about itself, one piece at a time (pure functions of a situation)."""

from __future__ import annotations

import random

from cyborg.modules.self_talk import (
    FALLBACK_WORDS,
    Situation,
    doing,
    fallback,
    feeling,
    pad_in_words,
)
from cyborg.modules.understanding import Understander


def test_the_pad_point_is_read_out_in_words() -> None:
    assert pad_in_words((0.5, -0.2, 0.0)) == "very cheerful, sleepy and at ease"
    assert pad_in_words((-0.15, 0.0, -0.5)) == "gloomy, calm and very unsure of myself"


def test_how_it_feels_names_its_emotion_and_mood() -> None:
    line = feeling(
        Situation("conversation", pad=(0.5, 0.4, 0.2), emotion="elated"), random.Random(1)
    )
    assert "elated" in line and "very cheerful" in line and "very lively" in line


def test_what_it_is_doing_says_why_and_what_the_motivator_chose() -> None:
    situation = Situation(
        "conversation",
        previous="navigation_moving",
        cause="conversation_detected",
        motive="navigation_emotional",
        motive_emotion="unconcerned",
    )
    for seed in range(20):  # each wording
        line = doing(situation, random.Random(seed))
        assert line.startswith("I am talking with you, because you spoke to me while I was")
        assert "wander around" in line and "relaxed" in line
        assert len(line.split()) <= 25  # short (issue 28; the labelled self-11 allows 25)


def test_after_a_finished_activity_it_names_that_activity_once() -> None:
    for cause, previous, finished in (
        ("navigation_feedback_completed", "navigation_talking", "telling you about a place"),
        ("succeeded", "joke", "telling jokes"),
    ):
        line = doing(Situation("conversation", previous=previous, cause=cause), random.Random(0))
        assert line == f"I am talking with you: I have just finished {finished}."


def test_a_fallback_is_short_and_names_one_ability_that_fits() -> None:
    rng = random.Random(0)
    abilities = ("tell you where a place is", "tell you a joke", "play some music")
    lines = {fallback(abilities, rng) for _ in range(300)}
    assert len(lines) >= 8  # varied
    for line in lines:
        assert len(line.split()) <= FALLBACK_WORDS
        assert sum(a in line for a in abilities) == 1
    assert "I can tell you where a place is." in lines  # the guide's own, where it fits
    assert fallback(("do " + "a very long thing " * 3,), rng) == "Sorry?"


def test_questions_about_the_robot_are_told_from_questions_about_other_things() -> None:
    parser = Understander()
    asked = {
        "what are you doing right now": "doing",
        "how are you feeling": "feeling",
        "how old are you": "age",
        "when were you born": "age",
        "who made you": "origin",
        "where do you come from": "origin",
        "what are you made of": "body",  # was its age ("what is your age", fuzzily)
        "what is inside you": "body",
        "can you see me": "body",
    }
    for text, intent in asked.items():
        assert parser.parse(text).intent == intent, text
    for text in ("how old is the universe", "purple monkey dishwasher"):
        assert parser.parse(text).intent is None, text
