"""One understanding for the whole robot: intents, slots, confidence, runner-up (issue 14)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.modules.corpus import read_corpus, score
from cyborg.modules.understanding import Understander, robot_intents
from cyborg.navigation.database import NavigationDatabase
from tests.cli import run_cli

CORPUS = Path(__file__).resolve().parents[1] / "data" / "understanding"
PARSER = Understander()


@pytest.fixture(scope="module")
def places(tmp_path_factory: pytest.TempPathFactory) -> list[object]:
    """The places of a fresh navigation database (the default map's)."""
    return list(NavigationDatabase(tmp_path_factory.mktemp("nav") / "navigation.db").locations())


def test_the_test_half_of_the_corpus_meets_the_targets(places: list[object]) -> None:
    result = score(read_corpus(CORPUS / "test.tsv"), places, PARSER)
    assert result.in_scope >= 100 and result.out_of_scope >= 20
    assert result.intent_accuracy >= 0.95, result.mistakes
    assert result.slot_accuracy >= 0.95, result.mistakes
    assert result.false_positive_rate <= 0.05, result.mistakes


def test_the_corpus_has_300_utterances_split_in_halves_that_do_not_overlap() -> None:
    dev = read_corpus(CORPUS / "dev.tsv")
    test = read_corpus(CORPUS / "test.tsv")
    assert len(dev) + len(test) >= 300
    assert not {u.text for u in dev} & {u.text for u in test}
    names = {i.name for i in robot_intents()} | {"yes", "no", "none"}
    assert {u.intent for u in dev + test} <= names


@pytest.mark.parametrize(
    ("text", "intent"),
    [
        ("tell me a joke", "joke_tell"),
        ("Play some music!", "music_play"),
        ("let's play Simon says", "simon_says_play"),
        ("what is your name?", "name"),
        ("thank you, bye", "goodbye"),
        ("can you stop asking questions?", "stop"),
        ("um what can you do", "abilities"),
        ("hey robot, tell me a joke", "joke_tell"),
        ("what do you think of the weather", "weather_tell"),
        ("yes please", "yes"),
    ],
)
def test_requests_are_understood(text: str, intent: str, places: list[object]) -> None:
    heard = PARSER.parse(text, places)
    assert heard.intent == intent
    assert heard.confidence >= 0.7 and not heard.unsure


@pytest.mark.parametrize(
    ("text", "place"),
    [
        ("I am looking for the cafeteria", "cafeteria"),
        ("which way is the elevator", "elevator"),
        ("where can i find entrance two", "entrance 2"),
    ],
)
def test_ways_of_asking_where_a_place_is(text: str, place: str, places: list[object]) -> None:
    heard = PARSER.parse(text, places)
    assert (heard.intent, heard.event, heard.place) == (
        "navigation_information",
        "navigation_information",
        place,
    )


def test_lead_the_way_with_a_number_word_is_a_command_to_show_the_way(places: list[object]) -> None:
    heard = PARSER.parse("lead the way to entrance two", places)
    assert (heard.event, heard.place, heard.show_way) == ("navigation_command", "entrance 2", True)


@pytest.mark.parametrize(
    "text", ["I don't want to go to the cafeteria", "I do not want a joke", "no music please"]
)
def test_a_negated_request_is_not_a_request(text: str, places: list[object]) -> None:
    heard = PARSER.parse(text, places)
    assert heard.intent not in ("navigation_command", "joke_tell", "music_play")
    assert heard.event is None


@pytest.mark.parametrize("text", ["I like turtles", "what is the capital of france", "banana"])
def test_out_of_scope_is_unsure_with_a_runner_up(text: str, places: list[object]) -> None:
    heard = PARSER.parse(text, places)
    assert heard.intent is None and heard.event is None
    assert heard.confidence < 0.7


def test_every_runner_up_is_another_intent(places: list[object]) -> None:
    heard = PARSER.parse("hey robot, tell me a joke", places)
    assert heard.runner_up == "greeting" and heard.runner_up_confidence < heard.confidence


def test_every_declared_event_is_one_the_default_behaviour_has() -> None:
    events = load_behaviour(default_behaviour_path()).events()
    declared = {i.event for i in robot_intents() if i.event is not None}
    assert declared <= events, declared - events
    assert len(Understander().abilities()) >= 8


def test_understand_on_the_command_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    db = str(tmp_path / "navigation.db")
    code, out, _ = run_cli(capsys, "understand", "take me to entrance two", "--json", "--db", db)
    assert code == 0
    data = json.loads(out)
    assert {"event", "place", "intent", "slots", "confidence", "runner_up"} <= set(data)
    assert (data["event"], data["place"], data["slots"]) == (
        "navigation_command",
        "entrance 2",
        {"place": "entrance 2"},
    )
    code, out, _ = run_cli(capsys, "understand", "tell me a joke", "--db", db)
    assert out.splitlines()[0] == "joke_tell"


def test_only_the_first_thousand_characters_are_understood() -> None:
    # a 1 MB line must not hold the loop: what lies beyond the limit is not read
    assert PARSER.parse(" " * 990 + "thank you").intent == "thanks"  # 999 characters
    assert PARSER.parse(" " * 997 + "thank you").intent is None  # read: "thank"


def test_only_the_first_characters_are_scored_for_sentiment() -> None:
    from cyborg.modules.sentiment import MAX_CHARS, sentiment

    padding = "x" * (MAX_CHARS - len("you are wonderful") - 1)
    assert sentiment(f"{padding} you are wonderful").pleasure > 0
    assert sentiment(f"{padding}xx you are wonderful").pleasure == 0


def test_a_sentence_heard_by_several_modules_is_parsed_once_and_each_gets_its_own_slots(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    parser = Understander()
    parsed: list[str] = []
    real = parser._parse

    def counted(text: str, places: Any) -> Any:
        parsed.append(text)
        return real(text, places)

    monkeypatch.setattr(parser, "_parse", counted)
    first = parser.parse("where is the cafeteria?")
    first.slots["place"] = "changed by one module"
    second = parser.parse("where is the cafeteria?")
    assert parsed == ["where is the cafeteria?"]
    assert second == real("where is the cafeteria?", ())
    parser.parse("where is the cafeteria?", ["cafeteria"])  # with places: parsed again
    assert len(parsed) == 2


@pytest.mark.parametrize(
    ("text", "intent"),
    [
        ("where am i?", "navigation_where_we_are"),
        ("where are we now", "navigation_where_we_are"),
        ("what is this place?", "navigation_where_we_are"),
        ("where is this place", "navigation_where_we_are"),
        ("i'm lost", "navigation_where_we_are"),
        ("where are you?", "navigation_where_we_are"),
        ("what is near here", "navigation_where_we_are"),
        ("are you a robot?", "name"),
        ("do you work here", "name"),
        ("who made you?", "origin"),
        ("where are you from", "origin"),
        ("where is the cafeteria", "navigation_information"),
        ("how far is the cafeteria?", "navigation_information"),
        ("is el6 far from here", "navigation_information"),
        ("which place do you like best", "navigation_favourite"),
    ],
)
def test_where_we_are_and_who_made_it_are_not_place_questions(
    places: list[object], text: str, intent: str
) -> None:
    """'Where am I?' was a question about a place called 'am', 'what is this place?' one
    about the robot's age, 'where do you come from?' one about a place 'come from', and
    'how far is the cafeteria?' was not understood at all."""
    assert PARSER.parse(text, places).intent == intent


@pytest.mark.parametrize(
    ("text", "intent", "place"),
    [
        ("I need to be in el5 in five minutes, help", "navigation_information", "el5"),
        ("i do not need to be in el5", None, None),
        ("can I follow you to entrance two", "navigation_command", "entrance 2"),
        ("follow me", "follower_follow", None),
        ("oh, so this is it?", "navigation_where_we_are", None),
    ],
)
def test_forms_of_the_dev_half_that_got_the_fallback_or_the_wrong_module(
    places: list[object], text: str, intent: str | None, place: str | None
) -> None:
    """'Can I follow you to entrance two' made the robot offer to follow the visitor."""
    heard = PARSER.parse(text, places)
    assert (heard.intent, heard.slots.get("place")) == (intent, place)
