"""Choosing what to say: a sentence of a purpose that fits the emotion, and saying a
place's name in it as a person would ('this is the cafeteria', 'an entrance', 'el6')."""

from __future__ import annotations

import random
import re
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


WITHOUT_ARTICLE = frozenset({"home"})
"""Place names said without 'the' (besides codes with a digit and capitalised names)."""

_SLOT = re.compile(r"\b(?:(the|a|an) )?" + PLACEHOLDER + r"\b", re.IGNORECASE)
_VOWEL_SOUND = re.compile(r"^(?:[aeio]|u(?!ni|se|su|ro))", re.IGNORECASE)
"""Names that take 'an': a vowel sound first ('an entrance', but 'a university room')."""


def takes_article(name: str) -> bool:
    """Whether `name` is said with 'the': a common noun ('the cafeteria'), not a room code
    ('el6', 'entrance 2'), a capitalised proper name ('Glassgarden') or 'home'."""
    return not (
        any(ch.isdigit() for ch in name)
        or name[:1].isupper()
        or name.casefold() in WITHOUT_ARTICLE
        or name.casefold().startswith(("the ", "a ", "an "))
    )


def the_place(name: str) -> str:
    """The place as a sentence names it: 'the cafeteria', 'el6'."""
    return f"the {name}" if takes_article(name) else name


def a_place(name: str) -> str:
    """The place with an indefinite article where it takes one: 'an entrance', 'el6'."""
    if not takes_article(name):
        return name
    return f"{'an' if _VOWEL_SOUND.match(name) else 'a'} {name}"


def fill(text: str, place: str | None) -> str:
    """`text` with `LOCATION` replaced by the place, articles made to agree: 'this is
    LOCATION' and 'the LOCATION' say 'the cafeteria' or 'el6', 'a LOCATION' says 'an
    entrance'; a replacement that opens a sentence is capitalised."""

    def name(match: re.Match[str]) -> str:
        article = match.group(1)
        if place is None:
            said = "that place"
        elif article is not None and article.lower() in ("a", "an"):
            said = a_place(place)
        else:
            said = the_place(place)
        opening = text[: match.start()].rstrip()
        if (article or "")[:1].isupper() or not opening or opening[-1] in ".!?":
            said = said[:1].upper() + said[1:]
        return said

    return _SLOT.sub(name, text)
