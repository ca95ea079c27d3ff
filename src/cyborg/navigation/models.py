"""The records of the navigation database and the vocabularies they use."""

from __future__ import annotations

import datetime as _dt
import math
import unicodedata
from dataclasses import dataclass, field

from cyborg.modules.self_talk import PURPOSES as CONVERSATION_PURPOSES

EMOTIONS: tuple[str, ...] = (
    "neutral",
    "angry",
    "bored",
    "curious",
    "dignified",
    "elated",
    "inhibited",
    "puzzled",
    "loved",
    "unconcerned",
)

PURPOSES: dict[str, str] = {
    "opinion": "what the robot thinks of a place (chosen by emotion)",
    "show_way": "said on arrival after showing a user the way",
    "ask_show_way": "offers to show the way after 'where is ...' (said after the directions)",
    "directions": "where a place is: WHERE becomes the distance, the side and the places passed",
    "here": "the answer to 'where is ...' (and to 'where are we?') when the robot is at that place",
    "time": "the answer to 'what time is it?': TIME becomes the time ('3:05 in the afternoon')",
    "date": "the answer to 'what day is it?': DATE becomes the day ('Monday, 14 December')",
    "favourite": "the answer to 'what is your favourite place?': LOCATION is the pleasantest",
    "nearest": "the answer to 'where are we?' away from every place: LOCATION is the nearest, "
    "WHERE its distance and side",
    "lost": "the answer to 'where are we?' when the robot does not know where it is",
    "no_opinion": "'what do you think of ...?' about something that is not a place it knows",
    "confirm": "accepts a command ('At once.')",
    "refuse": "refuses a command (when angry)",
    "declined": "answer to a 'no' after the show-the-way question",
    "stuck": "the base could not reach the place",
    "unreachable": "the robot knows the place but has no route to it from where it is",
    "unknown_place": "a question about a place the robot does not know (and no help desk)",
    "ask_there": "before the way to the help desk, for a place the robot does not know",
    "no_hours": "before the way to a place whose opening hours the visitor asked: the robot "
    "keeps none",
    "ask_here": "for a place the robot does not know, standing at the help desk",
    "joke": "a joke the joke module tells (LOCATION is not replaced)",
    "new_destination": "on the way, a new place replaces the current one (DISTANCE, DURATION)",
    "same_destination": "on the way, a command for the place it is already going to",
    "trip_cancelled": "on the way, the visitor said 'never mind': the robot stops and waits",
    "trip_how_long": "on the way, 'how long?': DURATION and DISTANCE of the route left",
    "trip_how_far": "on the way, 'how far is it?': DISTANCE and DURATION of the route left",
    "trip_where_to": "on the way, 'where are we going?': LOCATION and the route left",
    "trip_where_is": "on the way, 'where is X?' for another place: DISTANCE from here",
    "trip_wandering": "while wandering, 'where are we going?' or 'how long?'",
    "trip_hello": "on the way, a visitor's hello: LOCATION is where the trip goes",
    "trip_abilities": "on the way, 'what can you do?': what a visitor can ask while walking",
    "trip_later": "on the way, a request for another activity ('tell me a joke'), done on "
    "arrival: LOCATION is where the trip goes",
    **CONVERSATION_PURPOSES,
}
"""What a sentence is for; `LOCATION` in its text is replaced by the place's name, and
on the way `DISTANCE` and `DURATION` by what is left of the route ("about 15 metres",
"about 20 seconds")."""

HELP_DESK = "information desk"
"""Where a visitor can ask about a place the robot does not know: the robot says so and
offers the way there (a place named so, or with that alias, on the map)."""

RECURRENCES: tuple[str, ...] = ("daily", "weekdays", "weekly")

MAX_COORDINATE_M = 1e6
"""Largest |x| or |y| of a place (1000 km): anything farther is a typo or a unit
mistake, and would overflow the base's arithmetic."""


def clean_name(name: str) -> str:
    """A name as stored and as looked up: Unicode NFC, control characters
    (tabs, newlines, ...) and runs of spaces turned into one space, trimmed."""
    text = unicodedata.normalize("NFC", str(name))
    text = "".join(" " if unicodedata.category(ch) == "Cc" else ch for ch in text)
    return " ".join(text.split())


def normalise_heading(degrees: float) -> float:
    """The same direction within (-180, 180] degrees (270 -> -90, -180 -> 180)."""
    turned = math.fmod(degrees, 360.0)
    if turned > 180.0:
        turned -= 360.0
    elif turned <= -180.0:
        turned += 360.0
    return turned + 0.0  # no -0.0


@dataclass(frozen=True, slots=True)
class Location:
    id: int
    name: str
    x: float
    """metres, map frame"""
    y: float
    heading: float = 0.0
    """degrees, counter-clockwise from the map's x axis"""
    crowded: bool = False
    pleasantness: float = 0.0
    """-1 (awful) .. 1 (lovely): the pleasure feedback while going there"""
    aliases: tuple[str, ...] = field(default_factory=tuple)
    tags: tuple[str, ...] = field(default_factory=tuple)
    """what the place is for, in a visitor's words ('food', 'coffee'): 'where can I get
    a coffee' finds the cafeteria"""

    def to_dict(self) -> dict[str, object]:
        return {
            "id": self.id,
            "name": self.name,
            "aliases": list(self.aliases),
            "tags": list(self.tags),
            "x": self.x,
            "y": self.y,
            "heading": self.heading,
            "crowded": self.crowded,
            "pleasantness": self.pleasantness,
        }


@dataclass(frozen=True, slots=True)
class CalendarEvent:
    id: int
    location: str
    start: _dt.datetime
    """naive local time, like the node clock's `datetime()`"""
    end: _dt.datetime
    recurrence: str | None = None
    ignore: bool = False

    def to_dict(self) -> dict[str, object]:
        return {
            "id": self.id,
            "location": self.location,
            "start": self.start.isoformat(),
            "end": self.end.isoformat(),
            "recurrence": self.recurrence,
            "ignore": self.ignore,
        }


@dataclass(frozen=True, slots=True)
class Sentence:
    id: int
    text: str
    purpose: str
    emotion: str | None = None
    """None: fits every emotion"""

    def to_dict(self) -> dict[str, object]:
        return {"id": self.id, "text": self.text, "purpose": self.purpose, "emotion": self.emotion}
