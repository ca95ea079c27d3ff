"""Hearing "stop": the one phrase every module must understand in every state.

`is_stop(text)` says whether a user's words tell the robot to stop what it is
doing ("stop", "wait", "halt", "be quiet", "hold on", "can you stop asking
questions?"). It reads speech-recogniser text (any case, no punctuation,
fillers, politeness) and leaves alone sentences that only contain the word
("don't stop", "where is the bus stop", "I can't wait to see the cafeteria").

The event it leads to is `STOP_EVENT`; the behaviour file gives it a
transition out of every state. The navigation module also stops the base by
itself on these words, so a stop cannot be lost to a busy controller.
"""

from __future__ import annotations

from cyborg.modules.intents import Intent
from cyborg.navigation.understanding import normalise

STOP_EVENT = "stop"
INTENTS = (
    Intent(
        "stop",
        STOP_EVENT,
        ("stop", "wait", "halt", "be quiet", "hold on"),
        "stop whatever I am doing when you say stop",
    ),
)


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


_LEAD = _words(
    "please robot cyborg hey hi ok okay now oh um uh er erm hmm well so just right "
    "and but no you can could would will kindly i said say"
)
"""Words that may come before the stop word ('okay robot please stop')."""

_TAIL = _words(
    "please now right there robot cyborg it that this a an the moment second sec minute "
    "bit for me us here immediately again thanks thank you ok okay everything all"
)
"""Words that may come after a short stop phrase ('stop right there please')."""

_SHORT = (
    ("stop",),
    ("halt",),
    ("wait",),
    ("freeze",),
    ("enough",),
    ("quiet",),
    ("silence",),
    ("be", "quiet"),
    ("shut", "up"),
    ("hold", "on"),
    ("hold", "it"),
    ("stand", "still"),
    ("stop", "talking"),
    ("stop", "moving"),
    ("stop", "driving"),
    ("stop", "there"),
    ("hang", "on"),
    ("keep", "quiet"),
    ("that", "is", "enough"),
)
"""Phrases that are a stop by themselves, with only lead and tail words around them."""

_VERBS = frozenset({"stop", "halt"})
"""Said first (after the lead words), these stop whatever follows ('stop asking questions')."""


def _strip_lead(words: list[str]) -> list[str]:
    i = 0
    while i < len(words) and words[i] in _LEAD:
        i += 1
    return words[i:]


def is_stop(text: str) -> bool:
    """Whether `text` tells the robot to stop."""
    words = normalise(text[:400])[:40]
    rest = _strip_lead(words)  # "don't stop" keeps "do not": not a stop
    if not rest:
        return False
    if rest[0] in _VERBS:
        return True
    for phrase in _SHORT:
        n = len(phrase)
        if tuple(rest[:n]) == phrase and all(w in _TAIL for w in rest[n:]):
            return True
    return False
