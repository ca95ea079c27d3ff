"""The path from sound to what the robot understood: recognition, places that change, and
the gate that keeps the robot from hearing itself."""

from __future__ import annotations

from functools import cache

import numpy as np

from cyborg.voice.audio import RATE, frames
from cyborg.voice.backends import make_recogniser
from cyborg.voice.listener import Listener
from tests.voice.speech import spoken
from tests.voice.test_vocabulary import Place

PLACES = [Place("cafeteria", ("canteen",)), Place("el6"), Place("elevator", ("lift",))]


@cache
def _listener() -> Listener:
    return Listener(make_recogniser(), PLACES)


def _hear(listener: Listener, samples: np.ndarray) -> list[tuple[str | None, str | None]]:
    return [(u.heard.event, u.heard.place) for u in listener.hear(samples)]


def test_a_question_about_a_place_is_understood() -> None:
    listener = _listener()
    assert _hear(listener, spoken("where is the cafeteria")) == [
        ("navigation_information", "cafeteria")
    ]
    assert _hear(listener, spoken("tell me a joke")) == [("joke_tell", None)]


def test_a_place_added_is_heard_once_the_vocabulary_follows() -> None:
    listener = Listener(make_recogniser(), PLACES)
    question = spoken("where is the library")
    assert ("navigation_information", "library") not in _hear(listener, question)
    assert listener.set_places([*PLACES, Place("library")])
    assert not listener.set_places([*PLACES, Place("library")])  # unchanged: not rebuilt
    assert "library" in listener.vocabulary.places  # type: ignore[union-attr]
    assert _hear(listener, question) == [("navigation_information", "library")]


def test_nothing_is_heard_while_gated_and_an_open_utterance_is_dropped() -> None:
    listener = _listener()
    question = spoken("where is the cafeteria")
    listener.gate(True)
    assert _hear(listener, question) == []
    listener.gate(False)
    # the gate closes halfway through: the first half is thrown away, not decoded
    pieces = frames(question)
    half = len(pieces) // 2
    heard = [u for f in pieces[:half] for u in listener.push(f)]
    assert listener.segmenter.in_speech
    listener.gate(True)
    heard += [u for f in pieces[half:] for u in listener.push(f)]
    listener.gate(False)
    heard += [u for f in frames(np.zeros(RATE, np.int16)) for u in listener.push(f)]
    heard += listener.flush()
    assert heard == []
    assert _hear(listener, question) == [("navigation_information", "cafeteria")]


def test_a_sentence_outside_the_vocabulary_has_a_lower_confidence() -> None:
    listener = _listener()
    [known] = listener.hear(spoken("where is the cafeteria"))
    strange = list(listener.hear(spoken("the quick brown fox jumps over the lazy dog")))
    assert strange and max(u.confidence for u in strange) < known.confidence / 10
