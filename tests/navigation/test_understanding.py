"""The parser, on the phrasings people use (table-driven) and on properties."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.navigation.defaults import PLACES as DEFAULTS
from cyborg.navigation.models import Location
from cyborg.navigation.understanding import normalise, understand

CMD, INFO, FEED = "navigation_command", "navigation_information", "navigation_feedback"

CASES: list[tuple[str, str | None, str | None]] = [
    # the thesis's own sentences
    ("go to entrance 2", CMD, "entrance 2"),
    ("move to the cafeteria", CMD, "cafeteria"),
    ("Where is the cafeteria?", INFO, "cafeteria"),
    ("Where is el6?", INFO, "el6"),
    ("What do you think of el6?", FEED, "el6"),
    # case and punctuation
    ("GO TO THE CAFETERIA!!!", CMD, "cafeteria"),
    ("where...is...the cafeteria", INFO, "cafeteria"),
    ("Go to: entrance 2.", CMD, "entrance 2"),
    # polite wrappers
    ("could you please take me to the cafeteria?", CMD, "cafeteria"),
    ("Would you kindly go to the elevator, please?", CMD, "elevator"),
    ("Please go to the waiting area now", CMD, "waiting area"),
    ("I would like you to move to el5", CMD, "el5"),
    ("Excuse me, do you know where the information desk is?", INFO, "information desk"),
    ("hey robot, can you tell me where the elevator is", INFO, "elevator"),
    # contractions
    ("where's the cafeteria", INFO, "cafeteria"),
    ("Where\u2019s entrance 2?", INFO, "entrance 2"),
    ("what's your opinion of the cafeteria", FEED, "cafeteria"),
    ("let's go to el6", CMD, "el6"),
    # articles and fillers
    ("go back to the home", CMD, "home"),
    ("go home", CMD, "home"),
    ("head over to the waiting area", CMD, "waiting area"),
    ("drive straight to the elevator", CMD, "elevator"),
    # multi-word names, aliases, letter/digit spacing
    ("go to EL6", CMD, "el6"),
    ("go to el 6", CMD, "el6"),
    ("move to the lift", CMD, "elevator"),
    ("where is the reception", INFO, "information desk"),
    ("where is entrance two", INFO, "entrance 2"),
    ("where is the second entrance", INFO, "entrance 2"),
    ("go to the entrance", CMD, "entrance"),
    # small typos
    ("go to the cafetria", CMD, "cafeteria"),
    ("where is the cafeteira", INFO, "cafeteria"),
    ("take me to the infromation desk", CMD, "information desk"),
    ("where is the elevater", INFO, "elevator"),
    ("go to entrence 2", CMD, "entrance 2"),
    # other ways to ask
    ("how do I get to the cafeteria?", INFO, "cafeteria"),
    ("where can I find the waiting area", INFO, "waiting area"),
    ("show me the way to el5", CMD, "el5"),
    ("what do you think about the elevator", FEED, "elevator"),
    ("do you like the cafeteria?", FEED, "cafeteria"),
    ("how do you feel about entrance 2", FEED, "entrance 2"),
    # no event: unknown places, negation, no keyword, wrong numbers
    ("go to entrance 3", None, None),
    ("where is el7", None, None),
    ("where is the library", None, None),
    ("don't go to the cafeteria", None, None),
    ("do not move to el6", None, None),
    ("the cafeteria is nice", None, None),
    ("hello", None, None),
    ("", None, None),
    ("what do you think of the weather", None, None),
    ("go to the el", None, None),
    ("go left", None, None),  # not 'lift': short names need an exact match
    ("go to my hobby", None, None),  # not 'lobby': a typo keeps the first letter
]


@pytest.mark.parametrize(("text", "event", "place"), CASES)
def test_phrasings(places: list[Location], text: str, event: str | None, place: str | None) -> None:
    heard = understand(text, places)
    assert (heard.event, heard.place) == (event, place)


def test_table_is_large_enough() -> None:
    assert len(CASES) >= 40


@pytest.mark.parametrize(
    ("text", "intent", "words"),
    [
        ("where is the library?", INFO, "library"),
        ("go to entrance 3", CMD, "entrance 3"),
        ("what do you think of the weather", FEED, "weather"),
    ],
)
def test_unknown_place_keeps_the_intent(
    places: list[Location], text: str, intent: str, words: str
) -> None:
    heard = understand(text, places)
    assert heard.event is None and heard.place is None
    assert heard.intent == intent
    assert heard.place_text == words


@pytest.mark.parametrize(
    ("text", "answer"),
    [
        ("yes", "yes"),
        ("Yes please!", "yes"),
        ("yeah sure", "yes"),
        ("yesss", "yes"),
        ("ok", "yes"),
        ("of course", "yes"),
        ("sure, why not", "yes"),
        ("no", "no"),
        ("No thanks.", "no"),
        ("nope", "no"),
        ("not now", "no"),
        ("never mind", "no"),
        ("hmm", None),
        ("the weather is nice", None),
    ],
)
def test_answers(places: list[Location], text: str, answer: str | None) -> None:
    assert understand(text, places, expecting_answer=True).answer == answer
    assert understand(text, places).answer is None  # only read when expected


def test_take_me_asks_to_be_shown_the_way(places: list[Location]) -> None:
    assert understand("take me to the cafeteria", places).show_way
    assert not understand("go to the cafeteria", places).show_way


def test_typos_are_counted(places: list[Location]) -> None:
    assert understand("go to the cafetria", places).typos == 1
    assert understand("go to the cafeteria", places).typos == 0


def test_short_names_allow_no_typo() -> None:
    assert understand("go to el5", ["el5"]).place == "el5"
    assert understand("go to ek5", ["el5"]).place is None
    assert understand("go to home", ["home"]).place == "home"
    assert understand("go to hime", ["home"]).place is None


def test_plain_strings_work_as_places() -> None:
    assert understand("where is the roof terrace", ["roof terrace"]).place == "roof terrace"


def test_normalise() -> None:
    assert normalise("Where's EL6?") == ["where", "is", "el", "6"]
    assert normalise("Café  Ünter") == ["cafe", "unter"]


KNOWN = [Location(i, p.name, p.x, p.y, aliases=p.aliases) for i, p in enumerate(DEFAULTS)]
_FILLERS = st.sampled_from(["", "please ", "could you ", "hey, ", "robot, "])


@settings(max_examples=60, deadline=None)
@given(
    place=st.sampled_from(["cafeteria", "entrance 2", "el6", "waiting area", "information desk"]),
    prefix=_FILLERS,
    upper=st.booleans(),
    end=st.sampled_from(["", "?", "!", ".", " please"]),
)
def test_commands_survive_wrapping(place: str, prefix: str, upper: bool, end: str) -> None:
    text = f"{prefix}go to the {place}{end}"
    if upper:
        text = text.upper()
    heard = understand(text, KNOWN)
    assert (heard.event, heard.place) == (CMD, place)


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=60))
def test_never_fails_and_events_name_known_places(text: str) -> None:
    heard = understand(text, KNOWN, expecting_answer=True)
    names = {p.name for p in KNOWN}
    assert (heard.event is None) == (heard.place is None)
    assert heard.place is None or heard.place in names


@pytest.mark.parametrize(
    ("name", "heard", "typos"),
    [
        ("hall", "hell", None),  # 4 letters: no typo
        ("lobby", "lobbx", 1),  # 5 letters: one
        ("lobby", "lobxx", None),
        ("kitchen", "kitchxn", 1),  # 7 letters: still one
        ("kitchen", "kitxhxn", None),
        ("workshop", "worksxop", 1),  # 8 letters: two
        ("workshop", "workxxop", 2),
        ("workshop", "wxrkxxop", None),
    ],
)
def test_the_typo_budget_grows_with_the_letters(name: str, heard: str, typos: int | None) -> None:
    understood = understand(f"go to the {heard}", [name])
    if typos is None:
        assert understood.place is None
    else:
        assert (understood.place, understood.typos) == (name, typos)


@pytest.mark.parametrize("places", [["kitchen", "kitchens"], ["kitchens", "kitchen"]])
def test_the_exact_name_beats_a_near_one_whatever_the_order(places: list[str]) -> None:
    understood = understand("go to the kitchen", places)
    assert (understood.place, understood.typos) == ("kitchen", 0)


def test_an_alias_without_words_does_not_hide_the_next_alias() -> None:
    kitchen = Location(1, "kitchen", 0.0, 0.0, aliases=("???", "cookhouse"))
    assert understand("go to the cookhouse", [kitchen]).place == "kitchen"
