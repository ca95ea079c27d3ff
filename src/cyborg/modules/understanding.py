"""One understanding for the whole robot: which intent a sentence asks for, and its slots.

Every module declares its intents next to its code (`INTENTS`, see
`cyborg.modules.intents`); `robot_intents()` gathers them. `Understander.parse`
reads speech-recogniser text (any case, no punctuation, fillers, politeness,
number words) and returns the best intent with its slots, a confidence in
[0, 1], the runner-up, and whether it is unsure.

How an intent is scored:
- stop ("stop", "be quiet") is recognised first, by `cyborg.modules.stop`;
- navigation's intents by its keyword rules with the known places
  (`cyborg.navigation.understanding`), which fill the `place` slot;
- every other intent by its cue words (a cue heard and not negated: 'joke',
  'selfie'), lowered by the words that are not in the intent's vocabulary, or
  by the closest of its example phrases (rapidfuzz's token-sort ratio);
- yes / no answers ('yes', 'sure', 'no thanks') as the intents `yes` and `no`.
A negation before a cue ('I don't want a joke') removes that intent. Below
`UNSURE_BELOW` the parser is unsure and names no intent: the robot asks back.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from rapidfuzz import fuzz
from rapidfuzz.distance import OSA

from cyborg.modules.intents import Intent
from cyborg.modules.stop import is_stop
from cyborg.navigation.understanding import INFORMATION, NamedPlace, normalise, understand

INTENT_MODULES: tuple[str, ...] = (
    "cyborg.modules.stop",
    "cyborg.navigation.understanding",
    "cyborg.modules.conversation",
    "cyborg.modules.questions",
    "cyborg.modules.music",
)
"""Modules whose `INTENTS` make up the robot's understanding."""

UNSURE_BELOW = 0.7
"""A best score below this is 'unsure': no intent."""
NAVIGATION_KNOWN = 0.97
NAVIGATION_UNKNOWN_PLACE = 0.8
CUE_SCORE = 0.92
CUE_PENALTY = 0.08
"""Score lost per word that is not in the intent's vocabulary."""
STATEMENT_STARTS = frozenset({"my", "his", "her", "their", "our", "the"})
STATEMENT_FACTOR = 0.8
"""A sentence opening like a statement about something ('my music is jazz') names a
cue word without asking for it."""

YES = Intent(
    "yes",
    None,
    ("yes", "sure", "okay", "of course", "why not", "yes please"),
    cues=(
        "yes",
        "yeah",
        "yep",
        "yup",
        "sure",
        "okay",
        "ok",
        "alright",
        "absolutely",
        "definitely",
        "certainly",
        "of course",
        "why not",
        "all right",
    ),
)
NO = Intent(
    "no",
    None,
    ("no", "no thanks", "not now", "maybe later", "not really"),
    cues=(
        "no",
        "nope",
        "nah",
        "never",
        "not now",
        "not really",
        "maybe later",
        "no thanks",
        "do not think so",
    ),
)


def _word_set(text: str) -> frozenset[str]:
    return frozenset(text.split())


FILLERS = _word_set(
    "please kindly um uh er erm hmm ah oh well so like just actually really maybe robot "
    "cyborg the a an some any could can would will you i me we us to let would like "
    "want wanna do does is are be it this that my your our for of very now okay ok today "
    "isnt arent dont there here"
)
"""Words that carry no intent of their own (politeness, fillers, function words)."""
NEGATIONS = frozenset({"not", "no", "never", "without"})
NEGATION_REACH = 4
"""A negation this many words before a cue negates it."""


RECENT = 32
"""Sentences whose parse (without places) an `Understander` keeps."""


@dataclass(frozen=True, slots=True)
class Heard:
    """What the parser understood in one sentence."""

    text: str
    intent: str | None
    """The best intent, or None when out of scope or unsure."""
    event: str | None
    """The event to send for it (navigation only with a known place)."""
    confidence: float
    slots: dict[str, str] = field(default_factory=dict)
    runner_up: str | None = None
    runner_up_confidence: float = 0.0
    unsure: bool = False
    candidate: str | None = None
    """The best guess even when unsure."""
    answer: str | None = None
    """'yes' / 'no' when the sentence reads as an answer."""
    show_way: bool = False

    @property
    def place(self) -> str | None:
        return self.slots.get("place")

    def to_dict(self) -> dict[str, Any]:
        return {
            "text": self.text,
            "event": self.event,
            "place": self.place,
            "intent": self.intent,
            "slots": dict(self.slots),
            "confidence": round(self.confidence, 3),
            "runner_up": self.runner_up,
            "runner_up_confidence": round(self.runner_up_confidence, 3),
            "unsure": self.unsure,
            "answer": self.answer,
        }


def robot_intents() -> list[Intent]:
    """Every module's declared intents, in `INTENT_MODULES` order."""
    out: list[Intent] = []
    for name in INTENT_MODULES:
        out.extend(getattr(importlib.import_module(name), "INTENTS", ()))
    return out


def _content(words: Sequence[str]) -> list[str]:
    return [w for w in words if w not in FILLERS]


def _stem(word: str) -> str:
    """'leaving' -> 'leav', 'jokes' -> 'joke': enough for cue words."""
    for suffix in ("ing", "ed", "s", "e"):
        if len(word) - len(suffix) >= 4 and word.endswith(suffix):
            return word[: -len(suffix)]
    return word


def _similar(word: str, cue: str) -> bool:
    if word == cue or _stem(word) == _stem(cue):
        return True
    if len(cue) < 6 or word[:1] != cue[:1]:
        return False  # 'think' is not 'thank'
    return OSA.distance(word, cue, score_cutoff=1) <= 1


def _cue_positions(words: Sequence[str], cue: str, skip: frozenset[str]) -> list[int]:
    """Where `cue` (a word, or words separated by spaces) starts in `words`; a cue ending
    in '$' only at the end of the sentence (fillers aside: 'what can you do, robot')."""
    at_end = cue.endswith("$")
    parts = cue.rstrip("$").split()
    n = len(parts)
    return [
        i
        for i in range(len(words) - n + 1)
        if words[i] not in skip
        and all(_similar(w, c) for w, c in zip(words[i : i + n], parts, strict=True))
        and not (at_end and _content(words[i + n :]))
    ]


@dataclass(frozen=True, slots=True)
class _Compiled:
    intent: Intent
    cues: tuple[str, ...]
    stems: frozenset[str]
    examples: tuple[str, ...]


class Understander:
    """The robot's parser over `intents` (default: `robot_intents()`)."""

    def __init__(self, intents: Iterable[Intent] | None = None) -> None:
        self.intents = list(robot_intents() if intents is None else intents)
        self._navigation = [i for i in self.intents if i.slots == ("place",)]
        self._phrase: list[_Compiled] = []
        for intent in [*self.intents, YES, NO]:
            if intent in self._navigation or intent.name == "stop":
                continue
            examples = tuple(" ".join(_content(normalise(e))) for e in intent.examples)
            vocabulary = {w for e in intent.examples for w in normalise(e) if w not in FILLERS}
            vocabulary.update(w for c in intent.cues for w in c.rstrip("$").split())
            stems = frozenset(_stem(w) for w in vocabulary)
            self._phrase.append(_Compiled(intent, intent.cues, stems, examples))

        self._recent: dict[str, Heard] = {}
        """The last `RECENT` parses without places, oldest first."""
        greeting = next((i for i in self.intents if i.name == "greeting"), None)
        self._social = frozenset(greeting.cues if greeting is not None else ())
        """Greeting words: 'hey, follow me' is a request, whatever the greeting."""

    def abilities(self) -> list[str]:
        """What the robot can do, from the intents' declared abilities."""
        return [i.ability for i in self.intents if i.ability]

    def parse(self, text: str, places: Iterable[str | NamedPlace] = ()) -> Heard:
        """What `text` means. Every line heard is parsed by the conversation, navigation
        and the motivator alike: without `places` the parse depends on the text alone,
        so the last `RECENT` results are kept and handed out again (a copy of the one
        mutable part, `slots`): a third of the parsing of a seeded hour."""
        if not (isinstance(places, tuple) and not places):
            return self._parse(text, places)
        kept = self._recent.get(text)
        if kept is None:
            kept = self._recent[text] = self._parse(text, ())
            if len(self._recent) > RECENT:
                del self._recent[next(iter(self._recent))]
        return replace(kept, slots=dict(kept.slots))

    def _parse(self, text: str, places: Iterable[str | NamedPlace]) -> Heard:
        text = text[:1000]
        words = normalise(text)[:200]
        if is_stop(text):
            return Heard(text, "stop", "stop", 1.0)
        nav = understand(text, places, expecting_answer=True)
        scores: dict[str, float] = {}
        slots: dict[str, str] = {}
        if nav.intent is not None and any(i.name == nav.intent for i in self._navigation):
            known = nav.place is not None
            scores[nav.intent] = (
                NAVIGATION_KNOWN - 0.02 * nav.typos
                if known
                else (NAVIGATION_UNKNOWN_PLACE if nav.place_text else 0.6)
            )
            if nav.place is not None:
                slots["place"] = nav.place
            elif nav.place_text:
                slots["place_text"] = nav.place_text
        # the words naming a place are not cues ('where is the music room'), except
        # after 'what do you think of' with no such place: that is a topic ('the weather')
        asked_where = nav.intent == INFORMATION or nav.place is not None
        place_words = frozenset((nav.place_text or "").split()) if asked_where else frozenset()
        content = _content(words)
        joined = " ".join(content)
        for compiled in self._phrase:
            score = self._phrase_score(compiled, words, content, joined, place_words)
            if score > 0:
                scores[compiled.intent.name] = max(scores.get(compiled.intent.name, 0.0), score)
        ranked = sorted(scores.items(), key=lambda kv: (-kv[1], kv[0]))
        if not ranked:
            return Heard(text, None, None, 0.0, answer=nav.answer, unsure=bool(content))
        best, confidence = ranked[0]
        runner, runner_conf = ranked[1] if len(ranked) > 1 else (None, 0.0)
        unsure = confidence < UNSURE_BELOW
        intent = None if unsure else best
        event = None
        if intent is not None:
            spec = next((i for i in self.intents if i.name == intent), None)
            event = spec.event if spec is not None else None
            if spec in self._navigation and "place" not in slots:
                event = None  # a place it does not know: answered, no event
        return Heard(
            text,
            intent,
            event,
            confidence,
            slots if intent in {i.name for i in self._navigation} else {},
            runner,
            runner_conf,
            unsure,
            best,
            nav.answer,
            nav.show_way,
        )

    def _phrase_score(
        self,
        compiled: _Compiled,
        words: list[str],
        content: list[str],
        joined: str,
        place_words: frozenset[str],
    ) -> float:
        cue_at = sorted(i for c in compiled.cues for i in _cue_positions(words, c, place_words))
        negated = any(
            any(w in NEGATIONS for w in words[max(0, i - NEGATION_REACH) : i]) for i in cue_at
        )
        answer_no = compiled.intent is NO
        if cue_at and negated and not answer_no:
            return 0.0
        score = 0.0
        if cue_at:
            strangers = sum(
                1 for w in content if _stem(w) not in compiled.stems and w not in self._social
            )
            # the intent named first wins a tie ('thanks for your help')
            score = CUE_SCORE - CUE_PENALTY * strangers - 0.001 * cue_at[0]
            if words[0] in STATEMENT_STARTS:
                score *= STATEMENT_FACTOR  # 'my name is anna' tells, it does not ask
        if joined:
            best = max((fuzz.token_sort_ratio(joined, e) for e in compiled.examples), default=0.0)
            if not answer_no and any(w in NEGATIONS for w in words):
                best *= 0.6  # 'do not take a picture' is not a request
            score = max(score, best / 100.0 * 0.9)
        return score


_DEFAULT: Understander | None = None


def default_understander() -> Understander:
    """One parser over the robot's intents, built once."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = Understander()
    return _DEFAULT
