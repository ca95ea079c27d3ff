"""The parser, on the phrasings people use (table-driven) and on properties."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.navigation.defaults import PLACES as DEFAULTS
from cyborg.navigation.models import Location
from cyborg.navigation.understanding import normalise, spoken_key, understand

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
        # issue 28's labelled answers to 'shall I show you the way?'
        ("can you take me", "yes"),
        ("could you walk me there", "yes"),
        ("thanks, I'll go myself", "no"),
        ("just curious, thanks", "no"),
        ("I will find it myself", "no"),
        ("do not take me", "no"),
        ("ok, I see it", "no"),  # it needs no leading: not the 'ok' of a yes
        ("ok thanks bye", "no"),  # leaving: never led away
        ("sure, goodbye", "no"),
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


@pytest.mark.parametrize(
    ("heard", "name"),
    [
        ("waitingarea", "waiting area"),  # one word fewer than the name
        ("cafe teria", "cafeteria"),  # one word more
    ],
)
def test_a_name_heard_with_one_word_more_or_fewer_is_found(heard: str, name: str) -> None:
    understood = understand(f"go to the {heard}", [name])
    assert (understood.place, understood.typos) == (name, 0)


_EIGHT = "north wing east corridor small quiet meeting room"


def test_a_name_of_the_longest_length_is_found_and_a_longer_one_is_not() -> None:
    assert understand(f"go to the {_EIGHT}", [_EIGHT]).place == _EIGHT
    nine = f"{_EIGHT} annex"
    assert understand(f"go to the {nine}", [nine]).place is None


def test_a_number_or_a_name_before_the_place_does_not_stop_the_search() -> None:
    # spans starting at '2' (a digit the name lacks) and at 'at' (followed by a digit)
    # come before the place and are passed over, not the end of the search
    assert understand("at 2 go to the kitchen", ["kitchen"]).place == "kitchen"
    # a place named before the keyword is passed over for the one after it
    understood = understand("from the kitchen go to the lobby", ["kitchen", "lobby"])
    assert (understood.event, understood.place) == (CMD, "lobby")


@pytest.mark.parametrize("places", [["kitchen", "kitchen table"], ["kitchen table", "kitchen"]])
def test_the_longer_of_two_exact_names_wins_whatever_the_order(places: list[str]) -> None:
    assert understand("go to the kitchen table", places).place == "kitchen table"


@pytest.mark.parametrize(
    ("text", "event"),
    [
        ("never go to the kitchen", None),  # the negation is the first word
        ("i do not really want to go to the kitchen", None),  # four words before the verb
        ("no i would like to go to the kitchen", CMD),  # five words before: not the verb's
    ],
)
def test_a_negation_counts_within_four_words_before_the_verb(text: str, event: str | None) -> None:
    assert understand(text, ["kitchen"]).event == event


def test_a_command_takes_four_filler_words_before_the_place_and_no_more() -> None:
    assert understand("go back over to the kitchen", ["kitchen"]).place == "kitchen"
    assert understand("go now back over to the kitchen", ["kitchen"]).place is None


def test_the_spoken_key_is_the_normalised_words_with_single_spaces() -> None:
    assert spoken_key("  Café-EL6 ") == "cafe el 6"
    assert spoken_key("waiting   area") == "waiting area"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("Where\u2019s the lift", ["where", "is", "the", "lift"]),  # a typographic apostrophe
        ("where`s the lift", ["where", "is", "the", "lift"]),  # a backtick for one
        ("'don't'", ["do", "not"]),  # quotes around a contraction
        ("'the cafeteria's'", ["the", "cafeteria"]),
        ("the cafeteria's door", ["the", "cafeteria", "door"]),
        ("rock'n'roll", ["rocknroll"]),  # an apostrophe inside a word goes
        ('"go to the lift"', ["go", "to", "the", "lift"]),  # leading punctuation
        ("entrance two three", ["entrance", "2", "3"]),
    ],
)
def test_normalise_apostrophes_quotes_and_numbers(text: str, words: list[str]) -> None:
    assert normalise(text) == words


def test_a_name_in_three_pieces_is_not_a_name() -> None:
    assert understand("go to the ca fe teria", ["cafeteria"]).place is None


def test_a_place_named_with_common_words_is_found_when_heard_exactly() -> None:
    assert understand("go to IT", ["IT"]).place == "IT"


def test_a_near_miss_that_changes_the_first_letter_does_not_stop_the_search() -> None:
    assert understand("my hobby aside, go to the lobby", ["lobby"]).place == "lobby"


def test_two_places_after_the_verb_the_first_one_is_meant() -> None:
    places = ["kitchen", "waiting area"]
    assert understand("go to the kitchen or the waiting area", places).place == "kitchen"
    assert understand("go to the kitchen waiting area", places).place == "kitchen"


def test_a_tie_between_two_near_names_goes_to_the_one_listed_first() -> None:
    assert understand("go to the kitchan", ["kitchen", "kitchon"]).place == "kitchen"
    assert understand("go to the kitchan", ["kitchon", "kitchen"]).place == "kitchon"


def test_a_negated_command_does_not_hide_the_next_one() -> None:
    understood = understand("do not go to the kitchen, go to the lobby", ["kitchen", "lobby"])
    assert (understood.event, understood.place) == (CMD, "lobby")


def test_a_request_naming_a_known_place_beats_an_earlier_one_that_does_not() -> None:
    understood = understand("go left and then go to the kitchen", ["kitchen"])
    assert (understood.event, understood.place) == (CMD, "kitchen")


@pytest.mark.parametrize(
    ("text", "intent", "words"),
    [
        ("go to the library and find the gym", CMD, "library"),
        ("where is the library? then go to the gym", INFO, "library"),
    ],
)
def test_with_no_known_place_the_first_request_is_kept(text: str, intent: str, words: str) -> None:
    understood = understand(text, ["kitchen"])
    assert (understood.event, understood.intent) == (None, intent)
    assert (understood.place_text or "").split()[0] == words


def test_an_unknown_place_is_heard_as_at_most_three_words() -> None:
    assert understand("where is the old red brick library", []).place_text == "old red brick"


@pytest.mark.parametrize("places", [[], ["kitchen"]])
def test_every_field_is_filled_with_a_known_place_and_without(places: list[str]) -> None:
    heard = understand("yes, take me to the kitchen", places, expecting_answer=True)
    known = bool(places)
    assert heard.to_dict() == {
        "event": CMD if known else None,
        "place": "kitchen" if known else None,
        "answer": "yes",
        "intent": CMD,
        "place_text": "kitchen",
        "show_way": True,
        "typos": 0,
        "reason": "'kitchen' is the place's name" if known else None,
        "hours": False,
    }


@pytest.mark.parametrize(
    "text",
    [
        "is the cafeteria open?",
        "is the cafeteria still open",
        "when does the cafeteria close?",
        "what are the opening hours of the cafeteria",
        "is the cafeteria closed today",
    ],
)
def test_when_a_place_is_open_is_a_question_about_that_place(text: str) -> None:
    heard = understand(text, ["cafeteria", "lift"])
    assert (heard.event, heard.place, heard.hours) == (INFO, "cafeteria", True), text


def test_open_and_close_alone_ask_no_hours() -> None:
    assert understand("where is the cafeteria", ["cafeteria"]).hours is False
    near = understand("is the cafeteria close?", ["cafeteria"])  # near, not shut
    assert (near.event, near.place, near.hours) == (INFO, "cafeteria", False)
    assert understand("can you open the door", ["cafeteria"]).event is None


def test_the_place_is_reported_as_heard() -> None:
    heard = understand("go to the waitng area", ["waiting area"])
    assert (heard.place, heard.place_text, heard.typos) == ("waiting area", "waitng area", 1)


@pytest.mark.parametrize(
    ("text", "asked"),
    [
        ("I need a toilet", "toilet"),
        ("is there a pharmacy here", "pharmacy"),
        ("are there lockers", "lockers"),
        ("I want a bathroom", "bathroom"),
        ("I don't need a toilet", None),
        ("the toilet was dirty", None),  # no need: not a question about a place
    ],
)
def test_a_need_for_a_facility_the_map_lacks_is_a_place_question(
    places: list[Location], text: str, asked: str | None
) -> None:
    heard = understand(text, places)
    if asked is None:
        assert heard.intent is None, heard
        return
    assert (heard.intent, heard.event, heard.place_text) == ("navigation_information", None, asked)
