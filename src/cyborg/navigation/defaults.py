"""The data a fresh navigation database starts with.

Coordinates come from the goals of the default map when it is installed (so
places and map agree); otherwise from the placeholders below.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

from cyborg.errors import CyborgError
from cyborg.modules.self_talk import SENTENCES as CONVERSATION_SENTENCES
from cyborg.navigation.map_places import DEFAULT_MAP, name_key, read_goals

log = logging.getLogger("cyborg.navigation")


@dataclass(frozen=True, slots=True)
class DefaultPlace:
    name: str
    aliases: tuple[str, ...]
    x: float
    y: float
    heading: float
    crowded: bool
    pleasantness: float
    tags: tuple[str, ...] = ()
    """what the place is for, in a visitor's words (see `Location.tags`)"""


# Placeholder coordinates (metres), used only when the default map is missing.
PLACES: tuple[DefaultPlace, ...] = (
    DefaultPlace(
        "information desk",
        ("info desk", "information", "reception"),
        5.0,
        5.0,
        0.0,
        True,
        0.3,
        ("appointment", "visitor pass", "check in", "sign in", "lost and found"),
    ),
    DefaultPlace(
        "cafeteria",
        ("cafe", "canteen", "kantina"),
        20.0,
        5.0,
        0.0,
        True,
        0.7,
        ("food", "eat", "coffee", "lunch", "drink", "snack", "tea", "hungry", "thirsty"),
    ),
    DefaultPlace(
        "entrance",
        ("main entrance", "front door", "entrance 1"),
        1.0,
        2.0,
        180.0,
        True,
        0.0,
        ("exit", "way out", "outside", "taxi", "bus"),
    ),
    DefaultPlace(
        "entrance 2",
        ("second entrance", "back entrance"),
        35.0,
        2.0,
        0.0,
        False,
        0.1,
        ("back door", "parking", "car park"),
    ),
    DefaultPlace("el5", ("el 5", "EL5"), 10.0, 18.0, 90.0, False, 0.2, ("lecture", "lecture hall")),
    DefaultPlace("el6", ("el 6", "EL6"), 25.0, 18.0, 90.0, False, 0.3, ("lab", "laboratory")),
    DefaultPlace(
        "waiting area",
        ("lobby", "waiting room"),
        12.0,
        8.0,
        0.0,
        True,
        -0.1,
        ("sit", "seat", "wait", "bench", "chair", "rest"),
    ),
    DefaultPlace(
        "elevator",
        ("lift", "elevators"),
        30.0,
        10.0,
        270.0,
        False,
        -0.3,
        ("upstairs", "downstairs", "floor", "upper floor", "wheelchair"),
    ),
    DefaultPlace(
        "home",
        ("dock", "charger", "charging station"),
        3.0,
        8.0,
        0.0,
        False,
        0.5,
        ("charge", "recharge", "battery"),
    ),
)

_HOME_TYPES = ("RobotHome", "Dock")


def default_places() -> tuple[list[DefaultPlace], bool]:
    """The default places and whether their coordinates came from the default map."""
    try:
        goals = read_goals(DEFAULT_MAP)
    except CyborgError as exc:
        log.info("default map not used for the places (%s): placeholder coordinates", exc)
        return list(PLACES), False
    by_key = {name_key(g.name): g for g in goals}
    homes = [g for g in goals if g.kind in _HOME_TYPES]
    places: list[DefaultPlace] = []
    matched = 0
    for place in PLACES:
        goal = by_key.get(name_key(place.name))
        if goal is None:
            for alias in place.aliases:
                goal = by_key.get(name_key(alias))
                if goal is not None:
                    break
        if goal is None and place.name == "home" and homes:
            goal = homes[0]
        if goal is None:
            log.warning("default map has no goal for %r: placeholder coordinates", place.name)
            places.append(place)
            continue
        matched += 1
        places.append(replace(place, x=goal.x, y=goal.y, heading=goal.heading))
    return places, matched == len(PLACES)


SENTENCES: tuple[tuple[str, str, str | None], ...] = (
    # (text, purpose, emotion)
    ("I am happy about LOCATION.", "opinion", "elated"),
    ("I like the LOCATION.", "opinion", "elated"),
    ("I love the LOCATION!", "opinion", "loved"),
    ("The LOCATION is my favourite place.", "opinion", "loved"),
    ("The LOCATION is a fine place for a robot like me.", "opinion", "dignified"),
    ("I hate the LOCATION.", "opinion", "angry"),
    ("Do not talk to me about the LOCATION.", "opinion", "angry"),
    ("The LOCATION is boring.", "opinion", "bored"),
    ("What is this place? The LOCATION, you say?", "opinion", "curious"),
    ("I wonder what is going on at the LOCATION today.", "opinion", "curious"),
    ("The LOCATION makes me a little sad.", "opinion", "inhibited"),
    ("The LOCATION? I am not sure what to think.", "opinion", "puzzled"),
    ("The LOCATION is alright, I suppose.", "opinion", "unconcerned"),
    ("The LOCATION is one of my regular stops.", "opinion", "neutral"),
    ("I think the LOCATION is nice.", "opinion", "neutral"),
    ("Here we are, this is LOCATION.", "show_way", None),
    ("Would you like me to show you the way?", "ask_show_way", None),
    ("Shall I show you the way?", "ask_show_way", None),
    ("The LOCATION is WHERE.", "directions", None),
    ("You will find the LOCATION WHERE.", "directions", None),
    ("This is the LOCATION, right here.", "here", None),
    ("The nearest place I know is the LOCATION, WHERE.", "nearest", None),
    ("We are not far from the LOCATION: it is WHERE.", "nearest", None),
    ("I am not sure where we are just now, sorry.", "lost", None),
    ("It is TIME.", "time", None),
    ("It is TIME right now.", "time", None),
    ("Today is DATE.", "date", None),
    ("It is DATE today.", "date", None),
    ("At once. Off to LOCATION.", "confirm", None),
    ("At once. Follow me to LOCATION.", "confirm", None),
    ("No. I do not feel like going to the LOCATION.", "refuse", "angry"),
    ("Okay, maybe another time.", "declined", None),
    ("I am stuck, I cannot get to the LOCATION.", "stuck", None),
    ("I know where the LOCATION is, but I cannot get there from here.", "unreachable", None),
    ("Sorry, I do not know that place yet.", "unknown_place", None),
    ("I do not know that place, but they can tell you at the LOCATION.", "ask_there", None),
    ("I do not know when the LOCATION is open, sorry.", "no_hours", None),
    ("I keep no opening hours, sorry, but here is the way.", "no_hours", None),
    ("I do not know that place, but they can tell you here, at the LOCATION.", "ask_here", None),
    ("Why did the robot go on holiday? It needed to recharge its batteries.", "joke", None),
    ("What is a robot's favourite music? Heavy metal.", "joke", None),
    ("Why was the robot so tired after the trip? It had a hard drive.", "joke", None),
    ("How does a robot eat its dinner? In megabytes.", "joke", None),
    ("Why did the robot cross the road? It was programmed to.", "joke", None),
    ("What do you call a robot that takes the long way round? R2 detour.", "joke", None),
    ("My favourite place here is the LOCATION.", "favourite", None),
    ("I like the LOCATION best. I always enjoy going there.", "favourite", None),
    ("I cannot say much about that. I do like showing people around, though.", "no_opinion", None),
    ("Hmm, I have no opinion on that. Ask me about a place here!", "no_opinion", None),
    # on the way (cyborg.navigation.on_the_way)
    ("All right, the LOCATION instead. It is DISTANCE from here.", "new_destination", None),
    ("Of course, let us go to the LOCATION instead.", "new_destination", None),
    ("We are already on our way to the LOCATION, DISTANCE to go.", "same_destination", None),
    ("All right, I will stop here. Just ask if you need me.", "trip_cancelled", None),
    ("Okay, no problem. I will wait here in case you need me.", "trip_cancelled", None),
    ("We will be there in DURATION, DISTANCE left to the LOCATION.", "trip_how_long", None),
    ("The LOCATION is DISTANCE from here, DURATION at my pace.", "trip_how_far", None),
    ("We are going to the LOCATION, DISTANCE from here.", "trip_where_to", None),
    (
        "The LOCATION is DISTANCE from here. Say take me to the LOCATION to go there instead.",
        "trip_where_is",
        None,
    ),
    (
        "Nowhere in particular, I am just looking around. Where would you like to go?",
        "trip_wandering",
        None,
    ),
    # small talk on the way (cyborg.navigation.trip_chat)
    ("Hello! We are on our way to the LOCATION.", "trip_hello", None),
    (
        "On the way, ask me how far it is, or name another place and we go there instead.",
        "trip_abilities",
        None,
    ),
    ("Gladly, once we are at the LOCATION.", "trip_later", None),
    ("Let us get to the LOCATION first, then I will ask you again.", "trip_later", None),
    *CONVERSATION_SENTENCES,
)
