"""Hearing what a visitor says to the robot on the way: "never mind", "how long", ...

A pure reading of speech-recogniser text, used by the navigation node only while
the robot drives somewhere (a change of destination is an ordinary command,
read by `cyborg.navigation.understanding`). It is kept apart from the place
parser: these phrases name no place, and must win over it ("where are we going"
would otherwise be a question about a place called "going").

Kinds:
- `CANCEL`: the visitor no longer wants the trip ("never mind", "forget it",
  "I will find it myself", "don't bother", "cancel that").
- `HOW_LONG`, `HOW_FAR`, `WHERE_TO`: questions about the trip, answered from
  the route that is left ("how long will it take", "are we there yet", "how far
  is it", "where are we going");
- `DOING`: "what are you doing?", on a trip answered as `WHERE_TO`.
"""

from __future__ import annotations

from typing import Literal

from cyborg.navigation.understanding import normalise

TripTalk = Literal["cancel", "how_long", "how_far", "where_to", "doing"]
CANCEL: TripTalk = "cancel"
HOW_LONG: TripTalk = "how_long"
HOW_FAR: TripTalk = "how_far"
WHERE_TO: TripTalk = "where_to"
DOING: TripTalk = "doing"
"""'What are you doing?': on a trip it is answered as where it goes; while wandering it
is the conversation's (which tells why it wandered)."""

_PHRASES: tuple[tuple[TripTalk, tuple[str, ...]], ...] = (
    (
        CANCEL,
        (
            "never mind",
            "nevermind",
            "forget it",
            "forget about it",
            "forget that",
            "find it myself",
            "find my own way",
            "find the way myself",
            "do not bother",
            "no need",
            "cancel that",
            "cancel the trip",
            "cancel it",
            "i changed my mind",
            "i have changed my mind",
        ),
    ),
    (
        HOW_LONG,
        (
            "how long",
            "how much longer",
            "how much time",
            "are we there yet",
            "when will we get there",
            "when will we be there",
            "when do we get there",
            "when do we arrive",
            "when will we arrive",
        ),
    ),
    (
        HOW_FAR,
        (
            "how far",
            "how many metres",
            "how many meters",
            "is it far",
            "much further",
            "much farther",
            "is it further",
        ),
    ),
    (
        WHERE_TO,
        (
            "where are we going",
            "where are we headed",
            "where are we heading",
            "where are you going",
            "where are you taking me",
            "where are you headed",
            "where do we go",
        ),
    ),
    (DOING, ("what are you doing", "what are we doing")),
)
"""Each kind's phrases, as normalised words ("don't" is read as "do not")."""

_NEGATIONS = frozenset({"not", "never"})


def _contains(words: list[str], phrase: list[str]) -> int | None:
    """Where `phrase` starts in `words`, or None."""
    n = len(phrase)
    for i in range(len(words) - n + 1):
        if words[i : i + n] == phrase:
            return i
    return None


def hear_trip_talk(text: str) -> TripTalk | None:
    """What the visitor says about the current trip, or None for anything else.

    A phrase right after "do not" / "not" does not count ("don't forget it"),
    except where the negation is the phrase itself ("never mind", "do not bother").
    """
    words = normalise(text)
    for kind, phrases in _PHRASES:
        for phrase in phrases:
            parts = phrase.split()
            at = _contains(words, parts)
            if at is None:
                continue
            if parts[0] not in _NEGATIONS and at > 0 and words[at - 1] in _NEGATIONS:
                continue
            return kind
    return None
