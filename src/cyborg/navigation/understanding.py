"""Understanding speech text: which navigation event a sentence asks for, and where.

The thesis's keyword rules ("go to"/"move to", "where is", "think of" + a known
place) made robust to how people speak: case and punctuation, polite wrappers,
contractions, articles and filler words, multi-word names and aliases,
letter/digit spacing ("EL6" = "el 6"), small typos within a bounded edit
distance (numbers must match exactly), and yes/no answers. A pure function.
"""

from __future__ import annotations

import itertools
import re
import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal, Protocol

from rapidfuzz.distance import OSA

from cyborg.modules.intents import Intent
from cyborg.navigation.defaults import PLACES as _DEFAULT_PLACES

COMMAND = "navigation_command"
INFORMATION = "navigation_information"
FEEDBACK = "navigation_feedback"
TIME = "navigation_time"
DATE = "navigation_date"
CLOCK_INTENTS = (TIME, DATE)
"""Questions the navigation module answers from the (simulated) clock: it keeps the
calendar, so it is the module that knows the time."""
FAVOURITE = "navigation_favourite"
"""'What is your favourite place?': answered from the places' pleasantness, which only
navigation keeps."""
WHERE_WE_ARE = "navigation_where_we_are"
"""'Where am I?', 'what is this place?': answered from the robot's position and the
places, which only navigation keeps."""

INTENTS = (
    Intent(
        COMMAND,
        COMMAND,
        ("go to the cafeteria", "take me to el6", "lead the way to the entrance"),
        "take you to a place",
        ("place",),
    ),
    Intent(
        INFORMATION,
        INFORMATION,
        ("where is the cafeteria", "how do I get to el6", "I am looking for the entrance"),
        "tell you where a place is",
        ("place",),
    ),
    Intent(
        FEEDBACK,
        FEEDBACK,
        ("what do you think of el6", "do you like the cafeteria"),
        "tell you what I think of a place",
        ("place",),
    ),
    Intent(
        TIME,
        None,
        ("what time is it", "what is the time", "do you know the time", "have you got the time"),
        cues=("what time", "the time$"),
    ),
    Intent(
        DATE,
        None,
        ("what day is it", "what is the date", "what is today", "which day is it today"),
        cues=("what day", "what date", "which day", "the date$", "is today$"),
    ),
    Intent(
        FAVOURITE,
        None,
        (
            "what is your favourite place",
            "which place do you like best",
            "what is your favorite spot here",
        ),
        cues=(
            "favourite place",
            "favorite place",
            "favourite spot",
            "favorite spot",
            "like best",
            "like most",
            "like the most",
            # a cue, not an example: as an example it was 'where' once its filler words
            # went, and caught every 'where is it?'
            "where do you like to be",
            "where do you like to go",
        ),
    ),
    Intent(
        WHERE_WE_ARE,
        None,
        (
            "where am i",
            "where are we",
            "where are we now",
            "what is this place",
            "what place is this",
            "what is this building",
            "i am lost",
        ),
        cues=(
            "where am i$",
            "where are we$",
            "where are you$",
            "where is this$",
            "where is this place",
            "what is near here",
            "what is around here",
            "what is nearby",
            "this is it$",
            "is this it$",
            "where are we now",
            "what is this place",
            "what place is this",
            "this building$",
            "i am lost",
            "i got lost",
            "i m lost",
        ),
    ),
)
"""Navigation's intents: the place ones read by the keyword rules below, the clock ones
and the favourite place by their example phrases (the robot's parser,
`cyborg.modules.understanding`)."""

Answer = Literal["yes", "no"]


class NamedPlace(Protocol):
    @property
    def name(self) -> str: ...

    @property
    def aliases(self) -> tuple[str, ...]: ...


# a place may also have `tags` (what it is for); read with getattr, as plain names have none


@dataclass(frozen=True, slots=True)
class Understanding:
    event: str | None
    """the event to emit: only set when the place is known"""
    place: str | None
    """the canonical name of the place"""
    answer: Answer | None = None
    """yes/no, only when an answer was expected"""
    intent: str | None = None
    """the event asked for, even when the place is unknown"""
    place_text: str | None = None
    """the words naming the place, as heard (normalised)"""
    show_way: bool = False
    """the user wants to be taken there ('take me to ...')"""
    typos: int = 0
    """edits between the heard words and the place's name"""
    reason: str | None = None
    """why this place: its name, an alias, a tag it is known by, or a correction
    ('the cafeteria is tagged coffee')"""
    hours: bool = False
    """the visitor asked when the place is open ('is the cafeteria open?'): the robot
    keeps no opening hours, says so, and tells the way"""

    def to_dict(self) -> dict[str, object]:
        return {
            "event": self.event,
            "place": self.place,
            "answer": self.answer,
            "intent": self.intent,
            "place_text": self.place_text,
            "show_way": self.show_way,
            "typos": self.typos,
            "reason": self.reason,
            "hours": self.hours,
        }


_CONTRACTIONS = {
    "where's": "where is",
    "wheres": "where is",
    "what's": "what is",
    "whats": "what is",
    "how's": "how is",
    "let's": "let us",
    "lets": "let us",
    "can't": "can not",
    "cannot": "can not",
    "won't": "will not",
    "don't": "do not",
    "dont": "do not",
    "doesn't": "does not",
    "didn't": "did not",
    "i'd": "i would",
    "i'm": "i am",
    "im": "i am",
    "you're": "you are",
    "it's": "it is",
    "that's": "that is",
    "goto": "go to",
    "gotta": "got to",
    "wanna": "want to",
}


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


_NUMBERS = {
    word: str(n)
    for n, word in enumerate(
        (
            "zero",
            "one",
            "two",
            "three",
            "four",
            "five",
            "six",
            "seven",
            "eight",
            "nine",
            "ten",
            "eleven",
            "twelve",
            "thirteen",
            "fourteen",
            "fifteen",
            "sixteen",
            "seventeen",
            "eighteen",
            "nineteen",
            "twenty",
        )
    )
}

_FILLER = _words(
    "the a an to towards toward into in at back over on of about my your our this that "
    "please now quickly right away straight up down for me us way where is are located "
    "there"
)
"""Words that may stand between a keyword and the place ('go back over to the ...')."""

_STOP = _FILLER | _words("it you i we he she they what how do does can could would")


@dataclass(frozen=True, slots=True)
class _Rule:
    intent: str
    words: tuple[str, ...]
    """a keyword sequence; '*' matches any one word"""
    gap: int
    """how many words may stand between the keyword and the place"""
    filler_only: bool
    """the gap must consist of filler words"""
    show_way: bool = False
    before: bool = False
    """the place comes before the keyword ('is the cafeteria any good')"""
    needs_place: bool = False
    """the keyword means this intent only with a known place ('how is the cafeteria' but
    not 'how is it going'; 'i need a coffee' but not 'i need help')"""
    hours: bool = False
    """the keyword asks when the place is open (`Understanding.hours`)"""


_NEED = ("need",)
"""A need is negated as a command is ('i do not need the cafeteria')."""
_TO_BE = ("to", "be")
"""Where the visitor must be ('I need to be in el5'), negated as a need is."""

_RULES: tuple[_Rule, ...] = (
    # commands: a motion verb, then (fillers and) the place
    *(
        _Rule(COMMAND, (verb,), 4, True)
        for verb in (
            "go",
            "move",
            "drive",
            "head",
            "walk",
            "roll",
            "navigate",
            "return",
            "come",
        )
    ),
    *(
        _Rule(COMMAND, (verb, obj), 5, True, True)
        for verb in (
            "take",
            "bring",
            "lead",
            "guide",
            "escort",
            "accompany",
            "show",
            "walk",
            # 'would you mind taking me to ...'
            "taking",
            "bringing",
            "leading",
            "guiding",
            "showing",
            "walking",
            "escorting",
        )
        for obj in ("me", "us")
    ),
    # questions about where a place is
    _Rule(INFORMATION, ("where",), 5, False),
    _Rule(INFORMATION, ("how", "*", "i", "get"), 3, True),
    _Rule(INFORMATION, ("how", "*", "we", "get"), 3, True),
    _Rule(INFORMATION, ("how", "to", "get"), 3, True),
    _Rule(INFORMATION, ("directions",), 3, True),
    _Rule(INFORMATION, ("looking", "for"), 3, True),
    _Rule(INFORMATION, ("which", "way"), 4, True),
    _Rule(INFORMATION, ("way", "to"), 3, True),
    _Rule(COMMAND, ("lead", "the", "way"), 3, True, True),
    # the visitor follows the robot there ('can I follow you to entrance two'): led
    _Rule(COMMAND, ("follow", "you"), 3, True, True),
    _Rule(COMMAND, ("show", "the", "way"), 3, True, True),
    _Rule(INFORMATION, ("find",), 3, True),
    # how far a place is: told with the way ('how far is it to the cafeteria', 'is el6 far')
    _Rule(INFORMATION, ("how", "far"), 4, False, needs_place=True),
    _Rule(INFORMATION, ("how", "long", "to"), 2, True, needs_place=True),
    _Rule(INFORMATION, ("far",), 1, True, before=True, needs_place=True),
    # a need that names the place ('i need the cafeteria'): told where it is, as a need
    # that only describes it is ('i need a coffee')
    _Rule(INFORMATION, _NEED, 2, True, needs_place=True),
    # where the visitor must be ('I need to be in el5 in five minutes'): told where it is
    _Rule(INFORMATION, _TO_BE, 2, True, needs_place=True),
    # when a place is open ('is the cafeteria open?', 'when does the cafeteria close',
    # 'opening hours of the cafeteria'): the robot has no hours to tell, only the way
    *(
        _Rule(INFORMATION, (word,), 2, False, before=True, needs_place=True, hours=True)
        for word in ("open", "opens", "closes", "closed")
    ),
    # 'is el6 close?' is how far it is (told with the way); 'when does it close' its hours
    _Rule(INFORMATION, ("close",), 2, True, before=True, needs_place=True),
    _Rule(INFORMATION, ("opening", "hours"), 3, True, needs_place=True, hours=True),
    _Rule(INFORMATION, ("opening", "times"), 3, True, needs_place=True, hours=True),
    # a place and 'please', alone ('the waiting area, please'): a request to go there
    _Rule(COMMAND, ("please",), 2, True, before=True, needs_place=True),
    # opinions
    _Rule(FEEDBACK, ("think", "of"), 3, True),
    _Rule(FEEDBACK, ("think", "about"), 3, True),
    _Rule(FEEDBACK, ("opinion",), 3, True),
    _Rule(FEEDBACK, ("thoughts",), 3, True),
    _Rule(FEEDBACK, ("feel", "about"), 3, True),
    _Rule(FEEDBACK, ("you", "like"), 3, True),
    _Rule(FEEDBACK, ("reckon", "about"), 3, True, needs_place=True),
    _Rule(FEEDBACK, ("reckon", "of"), 3, True, needs_place=True),
    _Rule(FEEDBACK, ("how", "is"), 1, True, needs_place=True),
    _Rule(FEEDBACK, ("any", "good"), 0, True, before=True, needs_place=True),
    _Rule(INFORMATION, ("point", "me"), 3, True),
    _Rule(INFORMATION, ("get", "to"), 3, True, needs_place=True),
    # forms from the labelled conversations: 'in which direction is the waiting room', 'is this the
    # lift' (said on arriving: told it is right here), 'what about the cafeteria' (after
    # an opinion of another place: an opinion of this one)
    _Rule(INFORMATION, ("which", "direction"), 3, True),
    _Rule(INFORMATION, ("what", "direction"), 3, True),
    _Rule(INFORMATION, ("is", "this"), 1, True, needs_place=True),
    _Rule(FEEDBACK, ("what", "about"), 1, True, needs_place=True),
)

_DEFAULT_TAGGED = _DEFAULT_PLACES
"""Whose tags tell a described need when the caller knows no places (the default ones)."""

_NEED_RULES: tuple[_Rule, ...] = tuple(
    _Rule(INFORMATION, (word,), 8, False, needs_place=True)
    for word in ("need", "want", "somewhere", "anywhere", "fancy")
)
"""A need that only a place's tags answer ('i need something to eat', 'is there somewhere
i can sit'): the visitor is told where that place is. Not negated ('i do not want ...')."""

_NEGATIONS = frozenset({"not", "never", "no"})
_CORRECTIONS = _words(
    "no not wait sorry mean actually rather instead scratch correction make change but"
)
"""Words between two places that make the second replace the first ('the cafeteria, no
wait, the lift'; 'not the cafeteria but the lift')."""
_ARTICLES = frozenset({"the", "a", "an"})
_CORRECTION_REACH = 6
"""At most this many words between a place and the one that corrects it."""
_BACK_REFERENCES = frozenset({"there", "it"})
"""'... at reception, can you walk me there': the place named before the request."""
_YES_PHRASES = (
    ("why", "not"),
    ("of", "course"),
    ("go", "ahead"),
    ("please", "do"),
    ("all", "right"),
    ("lead", "the", "way"),
    ("show", "me"),
)
_NO_PHRASES = (
    ("not", "now"),
    ("never", "mind"),
    ("no", "thanks"),
    ("not", "really"),
    ("maybe", "later"),
    ("no", "need"),
    ("do", "not"),
)
_DECLINE_PHRASES = (
    ("go", "myself"),
    ("find", "it", "myself"),
    ("by", "myself"),
    ("on", "my", "own"),
    ("just", "curious"),
    ("just", "asking"),
    ("just", "wondering"),
    ("i", "see", "it"),
    ("i", "can", "see", "it"),
)
"""Answers to 'shall I show you the way?' that decline without a 'no': 'thanks, I will go
myself', 'just curious, thanks' (from the labelled conversations: said after a 'where is')."""
_LEAD_PHRASES = (
    ("take", "me"),
    ("walk", "me"),
    ("bring", "me"),
    ("lead", "me"),
    ("guide", "me"),
)
"""Answers that accept the offer to lead by asking for it ('can you take me'); read only
after the no's, so 'do not take me' stays a no."""
_YES = _words(
    "yes yeah yea yep yup sure ok okay alright please certainly absolutely "
    "definitely affirmative indeed gladly correct right"
)
_NO = _words("no nope nah not never cancel negative")
_LEAVING = _words("bye goodbye farewell")
"""A visitor who says goodbye declines an offer, whatever else the line says ('ok thanks
bye'): the robot must not lead away someone who is leaving."""


MAX_TEXT_CHARS = 2000
"""Characters of one utterance normalised: a spoken sentence is far shorter, and garbage
input (a 1 MB line) must not stall every module that listens to speech."""


def normalise(text: str) -> list[str]:
    """Lower-case words without punctuation or accents, contractions expanded and
    letters split from digits ('EL6' -> 'el 6'); only the first MAX_TEXT_CHARS are read."""
    text = unicodedata.normalize("NFKD", text[:MAX_TEXT_CHARS])
    text = "".join(ch for ch in text if not unicodedata.combining(ch))
    text = text.lower().replace("\u2019", "'").replace("`", "'")
    words: list[str] = []
    for raw in re.split(r"[^\w']+", text):
        word = raw.strip("'_")
        if not word:
            continue
        expanded = _CONTRACTIONS.get(word)
        if expanded is None and word.endswith("'s"):
            expanded = word[:-2]  # the cafeteria's -> cafeteria
        for part in (expanded or word.replace("'", "")).split():
            if part in _NUMBERS:
                words.append(_NUMBERS[part])
                continue
            words.extend(re.findall(r"[^\W\d_]+|\d+", part))
    return words


def spoken_key(name: str) -> str:
    """How the parser hears a place name: two names with the same key ('Café' and
    'cafe', 'el-6' and 'el6') cannot be told apart in speech."""
    return " ".join(normalise(name))


_MAX_NAME_WORDS = 8
"""Longer place names are not matched."""

MAX_WORDS = 200
"""Words of one utterance looked at: a spoken sentence is far shorter, and matching is
linear in the words with a large constant, so garbage input (a 1 MB line) is cut
here instead of stalling every module for seconds."""


def _allowed_typos(name: str) -> int:
    letters = sum(ch.isalpha() for ch in name)
    if letters < 5:
        return 0
    return 1 if letters < 8 else 2


@dataclass(frozen=True, slots=True)
class _Candidate:
    canonical: str
    words: tuple[str, ...]
    joined: str
    digits: tuple[str, ...]
    allowed: int
    alias: bool = False


@dataclass(frozen=True, slots=True)
class _Match:
    start: int
    end: int
    place: str
    typos: int


def _candidates(places: Iterable[str | NamedPlace]) -> list[_Candidate]:
    out = []
    for place in places:
        names: tuple[str, ...]
        if isinstance(place, str):
            canonical, names = place, (place,)
        else:
            canonical, names = place.name, (place.name, *place.aliases)
        for i, name in enumerate(names):
            words = tuple(normalise(name))
            if not words:
                continue
            joined = "".join(words)
            digits = tuple(w for w in words if w.isdigit())
            allowed = _allowed_typos(joined)
            out.append(_Candidate(canonical, words, joined, digits, allowed, i > 0))
    return out


def _find_places(words: list[str], candidates: list[_Candidate]) -> list[_Match]:
    """Every span of `words` that names a place, best reading per start position."""
    best: dict[int, _Match] = {}
    spans: dict[tuple[int, int], tuple[str, tuple[str, ...], bool]] = {}
    for start in range(len(words)):
        for end in range(start + 1, min(len(words), start + _MAX_NAME_WORDS) + 1):
            span = words[start:end]
            spans[start, end] = (
                "".join(span),
                tuple(w for w in span if w.isdigit()),
                all(w in _STOP for w in span),
            )
    for cand in candidates:
        size = len(cand.words)
        for length in {size - 1, size, size + 1}:
            if length < 1:
                continue
            for start in range(0, len(words) - length + 1):
                end = start + length
                if (start, end) not in spans:
                    continue
                joined, digits, only_stop_words = spans[start, end]
                if digits != cand.digits:
                    continue
                if not cand.digits and end < len(words) and words[end].isdigit():
                    continue  # 'entrance 3' is not 'entrance'
                if abs(len(joined) - len(cand.joined)) > cand.allowed:
                    continue
                typos = OSA.distance(joined, cand.joined, score_cutoff=cand.allowed)
                if typos > cand.allowed:
                    continue
                if typos > 0 and (only_stop_words or joined[0] != cand.joined[0]):
                    continue  # a typo never hides a common word or the first letter
                match = _Match(start, end, cand.canonical, typos)
                old = best.get(start)
                if old is None or (typos, -(end - start)) < (old.typos, -(old.end - old.start)):
                    best[start] = match
    # drop matches inside a longer or better one ('entrance' inside 'entrance 2')
    chosen: list[_Match] = []
    for match in sorted(best.values(), key=lambda m: (m.typos, -(m.end - m.start), m.start)):
        if all(match.end <= c.start or match.start >= c.end for c in chosen):
            chosen.append(match)
    return sorted(chosen, key=lambda m: m.start)


def _rule_hits(words: list[str], rule: _Rule, matches: list[_Match]) -> list[int]:
    """Where the rule's keyword is in `words`: its end (exclusive), or for a rule whose
    place comes first, its start."""
    size = len(rule.words)
    hits = []
    for start in range(0, len(words) - size + 1):
        window = words[start : start + size]
        if all(k in ("*", w) for k, w in zip(rule.words, window, strict=True)):
            negatable = rule.intent == COMMAND or rule.words in (_NEED, _TO_BE)
            if negatable and _negated(words, start, matches):
                continue
            hits.append(start if rule.before else start + size)
    return hits


def _place_negated(words: list[str], place: _Match) -> bool:
    """'not the cafeteria': the place itself refused (a 'no' opens a correction instead:
    'no, the lift please')."""
    return any(w in ("not", "never") for w in words[max(0, place.start - 2) : place.start])


def _negated(words: list[str], start: int, matches: list[_Match]) -> bool:
    """A negation shortly before the verb: 'do not go', 'I do not want to go to ...'; not
    one that negates a place ('not the cafeteria, take me to the lift'); nor a 'no' that
    opens the sentence or comes before 'wait' ('no wait, take me to the lift instead')."""
    for at in range(max(0, start - 4), start):
        if words[at] not in _NEGATIONS:
            continue
        if words[at] == "no" and (at == 0 or words[at + 1 : at + 2] == ["wait"]):
            continue  # 'no wait, take me to the lift instead': a change of mind
        if words[at + 1 : at + 2] in (["the"], ["a"], ["an"]):
            continue  # 'not the cafeteria, ...': a thing negated, even one not known here
        nxt = at + 1
        while nxt < start and words[nxt] in _FILLER:
            nxt += 1
        if not any(m.start == nxt for m in matches):
            return True
    return False


def _stem(word: str) -> str:
    """'eating' -> 'eat', 'floors' -> 'floor', 'sitting' -> 'sit': tags and words are
    compared by this, so a tag need not list every form."""
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) - len(suffix) >= 3:
            word = word[: -len(suffix)]
            break
    if len(word) >= 4 and word[-1] == word[-2]:
        word = word[:-1]
    return word


@dataclass(frozen=True, slots=True)
class _TagHit:
    place: str
    tag: str
    start: int
    end: int


def _tag_hits(
    words: list[str], places: Iterable[str | NamedPlace], taken: list[_Match]
) -> list[_TagHit]:
    """The places whose tags the sentence uses, most tags first (then the earliest hit;
    then the order of the places): 'somewhere i can sit and wait' -> waiting area."""
    stems = [_stem(w) for w in words]
    named = {i for m in taken for i in range(m.start, m.end)}
    found: list[tuple[int, int, int, _TagHit]] = []
    for order, place in enumerate(places):
        if isinstance(place, str):
            continue
        hits: list[_TagHit] = []
        for tag in getattr(place, "tags", ()):
            parts = [_stem(w) for w in normalise(tag)]
            n = len(parts)
            if not n or all(w in _STOP for w in parts):
                continue
            for at in range(len(stems) - n + 1):
                if stems[at : at + n] == parts and not named & set(range(at, at + n)):
                    hits.append(_TagHit(place.name, tag, at, at + n))
                    break
        if hits:
            first = min(hits, key=lambda h: h.start)
            found.append((-len(hits), first.start, order, first))
    return [hit for *_, hit in sorted(found, key=lambda f: f[:3])]


def _answer(words: list[str]) -> Answer | None:
    def has(phrase: tuple[str, ...]) -> bool:
        n = len(phrase)
        return any(tuple(words[i : i + n]) == phrase for i in range(len(words) - n + 1))

    squeezed = [re.sub(r"(.)\1+", r"\1", w) for w in words]  # 'yesss' -> 'yes', 'noo' -> 'no'
    if any(has(p) for p in _YES_PHRASES):
        return "yes"
    if any(has(p) for p in (*_NO_PHRASES, *_DECLINE_PHRASES)) or any(w in _NO for w in squeezed):
        return "no"
    if _LEAVING & {*words, *squeezed}:
        return "no"
    if any(has(p) for p in _LEAD_PHRASES):
        return "yes"
    if any(w in _YES or s in _YES for w, s in zip(words, squeezed, strict=True)):
        return "yes"
    return None


def understand(
    text: str, places: Iterable[str | NamedPlace], expecting_answer: bool = False
) -> Understanding:
    """What `text` asks for. `places` are the known places (names or objects with
    `name`, `aliases` and optionally `tags`); an answer is read only when
    `expecting_answer`. A place may be named, named before the request and referred to
    ('at reception, can you walk me there'), corrected ('the cafeteria, no wait, the
    lift') or described by one of its tags ('where can I get a coffee')."""
    places = list(places)
    words = normalise(text)[:MAX_WORDS]
    answer = _answer(words) if expecting_answer else None
    candidates = _candidates(places)
    matches = _find_places(words, candidates)
    found: tuple[int, _Rule, _Match | None] | None = None
    best: tuple[int, int, int] | None = None
    blind = not places
    """The caller knows no places (the robot's parser in the conversation module, which
    leaves places to navigation): a request that would name one is still a request."""
    for rule in _RULES:
        for end in _rule_hits(words, rule, matches):
            place = _place_near(words, end, rule, matches)
            if place is not None and rule.before and _place_negated(words, place):
                continue  # 'not the cafeteria, please'
            if place is None and rule.needs_place and not (blind and _names_one(words, end, rule)):
                continue
            # a known place first, then the earliest keyword, then the longest there
            # ('walk me there' is 'walk me', which shows the way, not 'walk')
            size = len(rule.words)
            key = (0 if place is not None else 1, end if rule.before else end - size, -size)
            if best is None or key < best:
                found, best = (end, rule, place), key
    tag = None
    if found is None or found[2] is None:
        described = _tag_hits(words, places or _DEFAULT_TAGGED, matches)
        if described:
            tag = described[0]
        if found is None and tag is not None:
            found = _needing_rule(words, matches)
    if found is None:
        facility = _facility_asked(words)
        if facility is not None:  # a place it may not know: navigation says where to ask
            return Understanding(None, None, answer, INFORMATION, facility)
        return Understanding(None, None, answer)
    end, rule, match = found
    if match is None and tag is not None and blind:  # navigation will know which place
        text_heard = " ".join(words[tag.start : tag.end])
        return Understanding(None, None, answer, rule.intent, text_heard, rule.show_way)
    if match is None and tag is not None:
        return Understanding(
            rule.intent,
            tag.place,
            answer,
            rule.intent,
            " ".join(words[tag.start : tag.end]),
            rule.show_way,
            0,
            f"the {tag.place} is known for {tag.tag!r}",
            rule.hours,
        )
    if match is None:
        rest = [w for w in words[end:] if w not in _STOP][:3]
        return Understanding(None, None, answer, rule.intent, " ".join(rest) or None, rule.show_way)
    first = match
    match = _corrected(words, match, matches)
    reason = _why(match, words, candidates)
    if match is not first:
        earlier = " ".join(words[first.start : first.end])
        reason = f"corrected from {earlier!r}; {reason}"
    return Understanding(
        rule.intent,
        match.place,
        answer,
        rule.intent,
        " ".join(words[match.start : match.end]),
        rule.show_way,
        match.typos,
        reason,
        rule.hours or (rule.words == ("close",) and "when" in words[: match.start]),
    )


_CHANGE_OF_MIND = _CORRECTIONS | _words("meant after plan need prefer")
"""Words that make a bare place said on the way a new destination: 'no no, I meant the
front door', 'el6 after all', 'change of plan, I need the information desk'."""


def changed_mind(text: str, places: Iterable[str | NamedPlace]) -> str | None:
    """The place a visitor on a trip now wants, said without a request verb ('no sorry,
    el6 after all'), or None. Only for the way: elsewhere a bare place is no request.
    Corrections apply as in `understand` ('el6, not the cafeteria' is el6)."""
    places = list(places)
    words = normalise(text)[:MAX_WORDS]
    if not _CHANGE_OF_MIND & set(words):
        return None
    matches = _find_places(words, _candidates(places))
    if not matches:
        return None
    meant = _corrected(words, matches[0], matches)
    before = [w for w in words[max(0, meant.start - 2) : meant.start] if w not in _ARTICLES]
    if before[-1:] in (["not"], ["never"]):
        return None  # 'not the cafeteria': no place wanted ('no, el6' is a correction)
    return meant.place


def _names_one(words: list[str], at: int, rule: _Rule) -> bool:
    """Whether the words by the keyword name a thing ('the ...'), for a rule that needs a
    place when the places are not known: 'is the cafeteria any good', not 'how is it'."""
    if rule.before:
        return "the" in words[max(0, at - rule.gap - 3) : at - 1]
    return words[at : at + 1] == ["the"] and len(words) > at + 1


_FACILITIES = _words(
    "toilet toilets restroom restrooms bathroom bathrooms wc loo lavatory pharmacy shop "
    "kiosk atm library printer cloakroom locker lockers"
)
"""What visitors look for in a building that a map may not have. Asked for with a need
('I need a toilet', 'is there a pharmacy here'), it is a question about a place; when the
map has no such place, navigation says so and where to ask."""


def _facility_asked(words: list[str]) -> str | None:
    """The facility a need asks for ('i need a toilet': 'toilet'), or None."""
    named = [w for w in words if w in _FACILITIES]
    if not named:
        return None
    pairs = set(itertools.pairwise(words))
    if _needing_rule(words, []) is None and not pairs & {("is", "there"), ("are", "there")}:
        return None
    return named[0]


def _needing_rule(words: list[str], matches: list[_Match]) -> tuple[int, _Rule, None] | None:
    """The first need-like keyword rule that matched none of the places' names, for a
    sentence whose place is only described."""
    for rule in _NEED_RULES:
        hits = [h for h in _rule_hits(words, rule, matches) if not _negated(words, h - 1, [])]
        if hits:
            return hits[0], rule, None
    return None


def _why(match: _Match, words: list[str], candidates: list[_Candidate]) -> str:
    """How the words named the place: its name, an alias, or close to one of them."""
    heard = " ".join(words[match.start : match.end])
    own = [c for c in candidates if c.canonical == match.place]
    exact = next((c for c in own if " ".join(c.words) == heard), None)
    if exact is not None:
        if exact.alias:
            return f"{heard!r} is another name for the {match.place}"
        return f"{heard!r} is the place's name"
    return f"{heard!r} sounds like {match.place!r} ({match.typos} letter(s) off)"


def _corrected(words: list[str], match: _Match, matches: list[_Match]) -> _Match:
    """The last place meant: a place after `match` replaces it when a correction word
    stands between them or a negation before it ('not the cafeteria, the lift'), unless
    the later place is itself negated ('the elevator, not the cafeteria': the first)."""
    current = match
    while True:
        later = next((m for m in matches if m.start >= current.end), None)
        if later is None or later.start - current.end > _CORRECTION_REACH:
            return current
        between = words[current.end : later.start]
        before = words[max(0, current.start - 2) : current.start]
        if [w for w in between if w not in _ARTICLES][-1:] in (["not"], ["never"]):
            return current  # 'the elevator, not the cafeteria': the later place is refused
        if not (_CORRECTIONS & set(between) or _NEGATIONS & set(before)):
            return current
        current = later


def _place_near(words: list[str], at: int, rule: _Rule, matches: list[_Match]) -> _Match | None:
    """The place the keyword at `at` is about: after it (or before it, for a rule whose
    place comes first), or named earlier and referred to by 'there' ('... reception,
    can you walk me there')."""
    if rule.before:
        for match in reversed(matches):
            if match.end > at:
                continue
            gap = words[match.end : at]
            if len(gap) > rule.gap or (rule.filler_only and any(w not in _FILLER for w in gap)):
                return None
            return match
        return None
    place = _place_after(words, at, rule, matches)
    if place is not None:
        return place
    if _BACK_REFERENCES & set(words[at : at + rule.gap + 1]):
        earlier = [m for m in matches if m.end <= at]
        if earlier:
            return earlier[-1]
    return None


def _place_after(words: list[str], end: int, rule: _Rule, matches: list[_Match]) -> _Match | None:
    for match in matches:
        if match.start < end:
            continue
        gap = words[end : match.start]
        if len(gap) > rule.gap:
            return None
        if rule.filler_only and any(w not in _FILLER and w not in _NEGATIONS for w in gap):
            return None
        return match
    return None
