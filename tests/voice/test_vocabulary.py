"""The recogniser's vocabulary: built from every module's intents and the places, and
rebuilt when the places change."""

from __future__ import annotations

from dataclasses import dataclass

from cyborg.modules.understanding import robot_intents
from cyborg.voice.vocabulary import NAVIGATION_LEADS, build_vocabulary, number_words, spoken


@dataclass(frozen=True)
class Place:
    name: str
    aliases: tuple[str, ...] = ()


def test_every_intent_and_place_is_in_the_vocabulary() -> None:
    places = [Place("cafeteria", ("canteen",)), Place("el6", ("EL 6",))]
    vocabulary = build_vocabulary(robot_intents(), places)
    corpus = set(vocabulary.corpus())
    for intent in robot_intents():
        if intent.slots == ("place",):
            continue
        for example in intent.examples:
            assert " ".join(spoken(example)) in vocabulary.sentences, example
    assert {"cafeteria", "canteen", "el six"} == set(vocabulary.places)
    for leads in NAVIGATION_LEADS.values():
        assert f"{leads[0]} the cafeteria" in corpus
        assert f"{leads[0]} el six" in corpus
    grammar = vocabulary.jsgf()
    assert "<place> = cafeteria | canteen | el six;" in grammar


def test_words_the_dictionary_lacks_are_left_out_and_named() -> None:
    vocabulary = build_vocabulary(
        robot_intents(), [Place("kantina"), Place("cafeteria")], lambda w: w != "kantina"
    )
    assert vocabulary.places == ("cafeteria",)
    assert vocabulary.unknown_words == ("kantina",)


def test_numbers_are_spoken_as_words() -> None:
    assert spoken("Room 12b") == ["room", "twelve", "b"]
    assert number_words(305) == ["three", "hundred", "five"]
