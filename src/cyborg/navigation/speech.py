"""Choosing what to say: a sentence of a purpose that fits the emotion."""

from __future__ import annotations

import random
from collections.abc import Sequence

from cyborg.navigation.defaults import SENTENCES
from cyborg.navigation.models import Sentence

PLACEHOLDER = "LOCATION"


def matching(sentences: Sequence[Sentence], purpose: str, emotion: str) -> list[Sentence]:
    """The sentences for `purpose` that fit `emotion`, from the most to the least
    specific set that is not empty: that emotion, any emotion, neutral, all."""
    of_purpose = [s for s in sentences if s.purpose == purpose]
    for keep in (
        lambda s: s.emotion == emotion,
        lambda s: s.emotion is None,
        lambda s: s.emotion == "neutral",
        lambda s: True,
    ):
        found = [s for s in of_purpose if keep(s)]
        if found:
            return found
    return []


def choose(sentences: Sequence[Sentence], purpose: str, emotion: str, rng: random.Random) -> str:
    """The text of one matching sentence, each equally likely (the last included);
    the built-in sentences stand in when the database has none for `purpose`."""
    found = matching(sentences, purpose, emotion)
    if not found:
        builtin = [Sentence(0, text, p, e) for text, p, e in SENTENCES]
        found = matching(builtin, purpose, emotion)
    if not found:
        return ""
    return rng.choice(found).text


def fill(text: str, place: str | None) -> str:
    return text.replace(PLACEHOLDER, place if place else "that place")
