"""Understanding places by what they are for, corrections and more request forms.

The sentences are the issue's, as visitors to a university building say them; the
places are the default ones, with their default tags (a real database).
"""

from __future__ import annotations

import pytest

from cyborg.modules.understanding import Understander
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.models import Location
from cyborg.navigation.understanding import COMMAND, FEEDBACK, INFORMATION, understand

CMD, INFO, FEED = COMMAND, INFORMATION, FEEDBACK


@pytest.fixture
def places(db: NavigationDatabase) -> list[Location]:
    return db.locations()


@pytest.mark.parametrize(
    ("text", "event", "place", "tag"),
    [
        ("i need something to eat where can i go", INFO, "cafeteria", "eat"),
        ("where can i get a coffee around here", INFO, "cafeteria", "coffee"),
        ("how do i get upstairs", INFO, "elevator", "upstairs"),
        ("can you bring me somewhere i can sit and wait", CMD, "waiting area", "sit"),
        ("I want a cup of tea", INFO, "cafeteria", "tea"),
        ("is there anywhere i can sit down", INFO, "waiting area", "sit"),
        ("where do I go for lunch", INFO, "cafeteria", "lunch"),
    ],
)
def test_a_place_described_by_what_it_is_for(
    places: list[Location], text: str, event: str, place: str, tag: str
) -> None:
    heard = understand(text, places)
    assert (heard.event, heard.place) == (event, place)
    assert heard.reason is not None and repr(tag) in heard.reason and place in heard.reason


@pytest.mark.parametrize(
    "text",
    [
        "i am hungry",  # a feeling, not a request
        "i do not want any coffee",
        "what do you think of the weather",
        "wait",
        "i need help",
        # a refused need or place ('i need the cafeteria' and 'el6 please' are requests)
        "i do not need the cafeteria",
        "I dont need the lift",
        "not the cafeteria please",
        "the cafeteria is nice, please tell me more",
        "yes please",
    ],
)
def test_a_tag_alone_is_not_a_request(places: list[Location], text: str) -> None:
    assert understand(text, places).event is None


def test_a_place_the_user_added_tags_to_is_found_by_them(db: NavigationDatabase) -> None:
    db.add_location("roof terrace", 1, 2, tags=["fresh air", "smoke"])
    heard = understand("where can I get some fresh air", db.locations())
    assert (heard.event, heard.place) == (INFO, "roof terrace")
    assert heard.reason == "the roof terrace is known for 'fresh air'"


def test_the_place_named_wins_over_a_described_one(places: list[Location]) -> None:
    heard = understand("i could do with a coffee but first take me to el6", places)
    assert (heard.event, heard.place) == (CMD, "el6")


@pytest.mark.parametrize(
    ("text", "event", "place"),
    [
        ("go to the cafeteria no wait the lift", CMD, "elevator"),
        ("take me to the cafeteria, sorry, I mean el6", CMD, "el6"),
        ("not the cafeteria, take me to the lift", CMD, "elevator"),
        ("take me not to the cafeteria but to the entrance", CMD, "entrance"),
        ("where is el5 actually el6", INFO, "el6"),
        ("go to the cafeteria and then to the lift", CMD, "cafeteria"),  # no correction
        # the later place refused: the first stays (issue 28's labelled correct-10)
        ("take me to the elevator, not the cafeteria", CMD, "elevator"),
        ("where is el6 and not el5", INFO, "el6"),
    ],
)
def test_a_correction_takes_the_last_place_meant(
    places: list[Location], text: str, event: str, place: str
) -> None:
    heard = understand(text, places)
    assert (heard.event, heard.place) == (event, place)


def test_a_correction_says_so(places: list[Location]) -> None:
    heard = understand("go to the cafeteria no wait the lift", places)
    assert heard.reason == "corrected from 'cafeteria'; 'lift' is another name for the elevator"


@pytest.mark.parametrize(
    ("text", "event", "place", "show_way"),
    [
        ("would you mind taking me to el five", CMD, "el5", True),
        ("could you walk me to the entrance", CMD, "entrance", True),
        ("i have an appointment at reception can you walk me there", CMD, "information desk", True),
        ("is the cafeteria any good", FEED, "cafeteria", False),
        ("what do you reckon about the canteen", FEED, "cafeteria", False),
        ("how is the cafeteria", FEED, "cafeteria", False),
        ("can you point me to the lift", INFO, "elevator", False),
        ("I need to get to el6", INFO, "el6", False),
        ("in which direction is the waiting room", INFO, "waiting area", False),
        ("is this the lift", INFO, "elevator", False),
        ("what about the cafeteria", FEED, "cafeteria", False),
    ],
)
def test_more_request_forms(
    places: list[Location], text: str, event: str, place: str, show_way: bool
) -> None:
    heard = understand(text, places)
    assert (heard.event, heard.place, heard.show_way) == (event, place, show_way)


@pytest.mark.parametrize(
    "text",
    [
        "how is it going",
        "what do you reckon about the weather",
        "what about it",
        "is this the way",
    ],
)
def test_new_forms_need_a_known_place(places: list[Location], text: str) -> None:
    heard = understand(text, places)
    assert (heard.event, heard.intent) == (None, None)


@pytest.mark.parametrize(
    ("text", "intent"),
    [
        ("is the cafeteria any good", FEED),
        ("what do you reckon about the canteen", FEED),
        ("I want a cup of tea", INFO),
        ("is there anywhere i can sit down", INFO),
        ("can you bring me somewhere i can sit and wait", CMD),
        ("not the cafeteria, take me to the entrance", CMD),
    ],
)
def test_the_robots_parser_leaves_these_to_navigation(text: str, intent: str) -> None:
    """The conversation module parses without the places: it must still see a place
    request (and leave the answer to navigation) instead of answering 'did not get that'."""
    heard = Understander().parse(text)
    assert (heard.intent, heard.event) == (intent, None)


@pytest.mark.parametrize("text", ["how is it going", "how is the weather", "i need help"])
def test_the_robots_parser_keeps_the_rest(text: str) -> None:
    assert not (Understander().parse(text).intent or "").startswith("navigation")


@pytest.mark.parametrize(
    ("text", "event", "place"),
    [
        ("i need the cafeteria", INFO, "cafeteria"),  # told where, as 'i need a coffee'
        ("we need the lift now", INFO, "elevator"),
        ("I need to go to el6", CMD, "el6"),  # the motion verb still makes it a command
        ("the waiting area, please", CMD, "waiting area"),
        ("el6 please", CMD, "el6"),
        ("not the cafeteria, the waiting area please", CMD, "waiting area"),
        ("no, the lift please", CMD, "elevator"),  # a 'no' that opens a correction
    ],
)
def test_a_need_or_a_please_that_names_a_place(
    places: list[Location], text: str, event: str, place: str
) -> None:
    heard = understand(text, places)
    assert (heard.event, heard.place) == (event, place)
