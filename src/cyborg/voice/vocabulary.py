"""What the recogniser listens for: the sentences the robot understands, as a JSGF grammar.

Built from every module's intents (their example phrases and cue words, the
yes/no answers, stop) and from the places database (each name and alias after
navigation's carrier phrases: 'where is', 'take me to', 'what do you think of').
A grammar constrains the search to these sentences, which is what makes a small
offline recogniser usable on a robot (docs/voice.md has the figures). Words the
recogniser's dictionary lacks are reported and their sentences left out, so a
place named with an unknown word is said in the log, never a crash.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from cyborg.modules.intents import Intent
from cyborg.navigation.understanding import COMMAND, FEEDBACK, INFORMATION, NamedPlace, normalise

NAVIGATION_LEADS: dict[str, tuple[str, ...]] = {
    COMMAND: (
        "go to",
        "move to",
        "drive to",
        "head to",
        "walk to",
        "navigate to",
        "return to",
        "come to",
        "go back to",
        "take me to",
        "take us to",
        "bring me to",
        "lead me to",
        "guide me to",
        "escort me to",
        "show me the way to",
        "lead the way to",
        "show me",
        "i want to go to",
        "i need to go to",
        "can you take me to",
        "could you take me to",
        "please take me to",
    ),
    INFORMATION: (
        "where is",
        "where are",
        "where can i find",
        "how do i get to",
        "how can i get to",
        "how do we get to",
        "how to get to",
        "i am looking for",
        "we are looking for",
        "which way is",
        "what is the way to",
        "directions to",
        "can you tell me where is",
        "do you know where is",
        "where do i find",
    ),
    FEEDBACK: (
        "what do you think of",
        "what do you think about",
        "do you like",
        "how do you feel about",
        "what is your opinion of",
        "what are your thoughts on",
    ),
}
"""Carrier phrases before a place, by navigation intent (its keyword rules, spoken)."""

LEADS = ("please", "robot", "hey robot", "hey", "excuse me", "okay", "so", "can you", "could you")
"""What may come before a request."""
TAILS = ("please", "robot", "now", "thank you", "thanks")
"""What may come after it."""

_DIGITS = [
    *("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine"),
    *("ten", "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen"),
    *("eighteen", "nineteen"),
]
_TENS = ["_", "_", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"]


def number_words(number: int) -> list[str]:
    """0..999 as spoken words ('106' -> one hundred six); larger ones digit by digit."""
    if number < 20:
        return [_DIGITS[number]]
    if number < 100:
        tens, rest = divmod(number, 10)
        return [_TENS[tens], *([_DIGITS[rest]] if rest else [])]
    if number < 1000:
        hundreds, rest = divmod(number, 100)
        return [_DIGITS[hundreds], "hundred", *(number_words(rest) if rest else [])]
    return [_DIGITS[int(d)] for d in str(number)]


def spoken(text: str) -> list[str]:
    """`text` as the words a person says: normalised, digits as number words."""
    out: list[str] = []
    for word in normalise(text):
        out.extend(number_words(int(word)) if word.isdigit() else [word])
    return out


@dataclass(frozen=True, slots=True)
class Vocabulary:
    sentences: tuple[str, ...]
    """Request sentences without leads and tails (what the grammar lists)."""
    places: tuple[str, ...]
    """Place names and aliases as spoken."""
    unknown_words: tuple[str, ...] = ()
    """Words left out because the dictionary lacks them."""

    def jsgf(self) -> str:
        """The grammar: [lead] (sentence | navigation lead [the] place) [tail]."""

        def alternatives(items: Iterable[str]) -> str:
            return " | ".join(sorted(set(items))) or "<VOID>"

        leads = {lead: intent for intent, ls in NAVIGATION_LEADS.items() for lead in ls}
        return "\n".join(
            (
                "#JSGF V1.0;",
                "grammar cyborg;",
                "public <utterance> = [<lead>] (<sentence> | <navigation>) [<tail>];",
                f"<lead> = {alternatives(LEADS)};",
                f"<tail> = {alternatives(TAILS)};",
                f"<sentence> = {alternatives(self.sentences)};",
                "<navigation> = <carrier> [the] <place>;",
                f"<carrier> = {alternatives(leads)};",
                f"<place> = {alternatives(self.places)};",
                "",
            )
        )

    def corpus(self) -> list[str]:
        """Every sentence spelled out (what the language model is trained on): each
        request alone and with a lead and a tail, each carrier before each place."""
        # each request as often as a carrier phrase is followed by a place: otherwise the
        # hundreds of 'take me to <place>' outweigh the one 'take a selfie'
        out = list(self.sentences) * max(1, len(self.places))
        for lead in LEADS:
            out.extend(f"{lead} {s}" for s in self.sentences[:: max(1, len(LEADS))])
        for tail in TAILS:
            out.extend(f"{s} {tail}" for s in self.sentences[1 :: max(1, len(TAILS))])
        for leads in NAVIGATION_LEADS.values():
            for lead in leads:
                for place in self.places:
                    out.append(f"{lead} the {place}")
                    out.append(f"{lead} {place}")
        return out

    def arpa(self) -> str:
        """A trigram language model of `corpus()` (cyborg.voice.language_model)."""
        from cyborg.voice.language_model import arpa

        return arpa(self.corpus())

    def words(self) -> set[str]:
        found: set[str] = set()
        for text in (*self.sentences, *self.places, *LEADS, *TAILS):
            found.update(text.split())
        for leads in NAVIGATION_LEADS.values():
            for lead in leads:
                found.update(lead.split())
        found.add("the")
        return found


def intent_sentences(intents: Iterable[Intent]) -> list[str]:
    """Every phrase an intent lists, and each cue word on its own and in a request."""
    out: list[str] = []
    for intent in intents:
        if intent.slots == ("place",):
            continue  # navigation: its carrier phrases and the places
        out.extend(" ".join(spoken(e)) for e in intent.examples)
        for cue in intent.cues:
            words = " ".join(spoken(cue.rstrip("$")))
            out.append(words)
            if intent.event is not None and len(words.split()) == 1:
                out.extend((f"i want {words}", f"a {words}", f"some {words}"))
    return [s for s in out if s]


def build_vocabulary(
    intents: Iterable[Intent],
    places: Iterable[str | NamedPlace],
    known: Callable[[str], bool] = lambda word: True,
) -> Vocabulary:
    """The vocabulary of `intents` and `places`; sentences with a word `known` rejects are
    left out (and the word listed in `unknown_words`)."""
    unknown: set[str] = set()

    def keep(sentence: str) -> bool:
        missing = [w for w in sentence.split() if not known(w)]
        unknown.update(missing)
        return not missing

    names: list[str] = []
    for place in places:
        if isinstance(place, str):
            names.append(place)
        else:
            names.extend((place.name, *place.aliases))
    spoken_places = {" ".join(spoken(n)) for n in names}
    from cyborg.modules.understanding import NO, YES

    sentences = {s for s in intent_sentences([*intents, YES, NO]) if keep(s)}
    return Vocabulary(
        tuple(sorted(sentences)),
        tuple(sorted(p for p in spoken_places if p and keep(p))),
        tuple(sorted(unknown)),
    )
