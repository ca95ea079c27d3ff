"""Small talk on a trip: what the robot answers a visitor walking with it about anything
but the trip.

While the robot drives somewhere (`navigation_moving`, not wandering) the speaker is
navigation's, so the conversation module cannot answer there, and a visitor who asked
"what is your name?" on the way heard nothing. Navigation answers what a guide answers
while it walks, read by the robot's one parser (`default_understander`):
- its name, its age, thanks, "hello" (with where they are going), how it feels (its
  emotion and PAD point, as the conversation says it), what it can do on the way;
- a kind or unkind word it did not otherwise understand ("you are great"), as the
  conversation answers one;
- a request for another activity ("tell me a joke", "play some music") is promised for
  the arrival, and its event is sent as the trip ends (at the place, or when the visitor
  stops the trip with "never mind"), where that activity's state asks or acts; a stop
  forgets it.
Other words get no answer on the way: a guide does not say "Sorry?" over its driving to
a visitor's remark to someone else.

The sentences are the database's (purposes `name`, `age`, `thanks`, `pleased`, `hurt` as
in the conversation; `trip_hello`, `trip_abilities`, `trip_later` of its own).
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from cyborg.modules.self_talk import ANSWERS, Situation, feeling
from cyborg.modules.sentiment import sentiment
from cyborg.modules.understanding import Heard

OWN_PURPOSES = {"greeting": "trip_hello", "abilities": "trip_abilities"}
"""Intents answered on a trip by a sentence of their own (the conversation's welcome and
list of abilities do not fit a walk)."""

LATER = "trip_later"
"""The purpose of the promise to do a requested activity on arrival."""


@dataclass(frozen=True, slots=True)
class TripReply:
    """What the robot says to a visitor's line on a trip, and what it keeps for the end."""

    purpose: str | None = None
    """A sentence purpose to say (LOCATION: where the trip goes), or None."""
    text: str = ""
    """A sentence made here (how it feels), said when `purpose` is None."""
    request: str | None = None
    """An event to send when the trip ends (the visitor asked for it on the way)."""


def reply_on_the_way(heard: Heard, mood: Situation, rng: random.Random) -> TripReply | None:
    """The reply to `heard` said on a trip in `mood`; None when the robot says nothing.
    A navigation intent is never answered here (the trip's own listening takes those)."""
    intent = heard.intent
    if intent is not None and intent.startswith("navigation"):
        return None
    if heard.event is not None:
        return TripReply(LATER, request=heard.event)
    if intent == "feeling":
        return TripReply(text=feeling(mood, rng))
    if intent in OWN_PURPOSES:
        return TripReply(OWN_PURPOSES[intent])
    if intent in ANSWERS:
        return TripReply(ANSWERS[intent])
    if intent is None:
        felt = sentiment(heard.text).pleasure
        if felt != 0.0:
            return TripReply("pleased" if felt > 0 else "hurt")
    return None
