"""Understanding speech text: which navigation event a sentence asks for, and where.

The thesis's keyword rules ("go to"/"move to", "where is", "think of" + a known
place) made robust to how people speak: case and punctuation, polite wrappers,
contractions, articles and filler words, multi-word names and aliases,
letter/digit spacing ("EL6" = "el 6"), small typos within a bounded edit
distance (numbers must match exactly), and yes/no answers. A pure function.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal, Protocol

from rapidfuzz.distance import OSA

from cyborg.modules.intents import Intent

COMMAND = "navigation_command"
INFORMATION = "navigation_information"
FEEDBACK = "navigation_feedback"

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
)
"""Navigation's intents: read by the keyword rules below, not by example phrases."""

Answer = Literal["yes", "no"]


class NamedPlace(Protocol):
    @property
    def name(self) -> str: ...

    @property
    def aliases(self) -> tuple[str, ...]: ...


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

    def to_dict(self) -> dict[str, object]:
        return {
            "event": self.event,
            "place": self.place,
            "answer": self.answer,
            "intent": self.intent,
            "place_text": self.place_text,
            "show_way": self.show_way,
            "typos": self.typos,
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
        for verb in ("take", "bring", "lead", "guide", "escort", "accompany", "show")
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
    _Rule(COMMAND, ("show", "the", "way"), 3, True, True),
    _Rule(INFORMATION, ("find",), 3, True),
    # opinions
    _Rule(FEEDBACK, ("think", "of"), 3, True),
    _Rule(FEEDBACK, ("think", "about"), 3, True),
    _Rule(FEEDBACK, ("opinion",), 3, True),
    _Rule(FEEDBACK, ("thoughts",), 3, True),
    _Rule(FEEDBACK, ("feel", "about"), 3, True),
    _Rule(FEEDBACK, ("you", "like"), 3, True),
)

_NEGATIONS = frozenset({"not", "never", "no"})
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
_YES = _words(
    "yes yeah yea yep yup sure ok okay alright please certainly absolutely "
    "definitely affirmative indeed gladly correct right"
)
_NO = _words("no nope nah not never cancel negative")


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
        for name in names:
            words = tuple(normalise(name))
            if not words:
                continue
            joined = "".join(words)
            digits = tuple(w for w in words if w.isdigit())
            out.append(_Candidate(canonical, words, joined, digits, _allowed_typos(joined)))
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


def _rule_hits(words: list[str], rule: _Rule) -> list[int]:
    """End positions (exclusive) of the rule's keyword in `words`."""
    size = len(rule.words)
    hits = []
    for start in range(0, len(words) - size + 1):
        window = words[start : start + size]
        if all(k in ("*", w) for k, w in zip(rule.words, window, strict=True)):
            if rule.intent == COMMAND and _negated(words, start):
                continue
            hits.append(start + size)
    return hits


def _negated(words: list[str], start: int) -> bool:
    """A negation shortly before the verb: 'do not go', 'I do not want to go to ...'.
    A 'no' opening the sentence or followed by 'wait' is a change of mind, not a
    negation of the verb ('no wait, take me to the lift instead')."""
    before = range(max(0, start - 4), start)
    return any(
        words[i] in _NEGATIONS
        and not (words[i] == "no" and (i == 0 or words[i + 1] == "wait"))
        for i in before
    )


def _answer(words: list[str]) -> Answer | None:
    def has(phrase: tuple[str, ...]) -> bool:
        n = len(phrase)
        return any(tuple(words[i : i + n]) == phrase for i in range(len(words) - n + 1))

    squeezed = [re.sub(r"(.)\1+", r"\1", w) for w in words]  # 'yesss' -> 'yes', 'noo' -> 'no'
    if any(has(p) for p in _YES_PHRASES):
        return "yes"
    if any(has(p) for p in _NO_PHRASES) or any(w in _NO for w in squeezed):
        return "no"
    if any(w in _YES or s in _YES for w, s in zip(words, squeezed, strict=True)):
        return "yes"
    return None


def understand(
    text: str, places: Iterable[str | NamedPlace], expecting_answer: bool = False
) -> Understanding:
    """What `text` asks for. `places` are the known places (names or objects with
    `name` and `aliases`); an answer is read only when `expecting_answer`."""
    words = normalise(text)[:MAX_WORDS]
    answer = _answer(words) if expecting_answer else None
    matches = _find_places(words, _candidates(places))
    found: tuple[int, _Rule, _Match | None] | None = None
    for rule in _RULES:
        for end in _rule_hits(words, rule):
            place = _place_after(words, end, rule, matches)
            key = (0 if place is not None else 1, end)
            if found is None or key < (0 if found[2] is not None else 1, found[0]):
                found = (end, rule, place)
    if found is None:
        return Understanding(None, None, answer)
    end, rule, match = found
    if match is None:
        rest = [w for w in words[end:] if w not in _STOP][:3]
        return Understanding(None, None, answer, rule.intent, " ".join(rest) or None, rule.show_way)
    return Understanding(
        rule.intent,
        match.place,
        answer,
        rule.intent,
        " ".join(words[match.start : match.end]),
        rule.show_way,
        match.typos,
    )


def _place_after(words: list[str], end: int, rule: _Rule, matches: list[_Match]) -> _Match | None:
    for match in matches:
        if match.start < end:
            continue
        gap = words[end : match.start]
        if len(gap) > rule.gap:
            return None
        if rule.filler_only and any(w not in _FILLER for w in gap):
            return None
        return match
    return None
