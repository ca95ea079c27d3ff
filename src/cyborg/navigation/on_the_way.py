"""Listening on the way: what the navigation node does with a visitor's words mid-trip.

While the robot drives somewhere (`navigation_moving`, not wandering) a visitor
walks with it and talks:
- a new destination ("no wait, I want to go to el6 instead", or a bare place with a
  change of mind: "no no, I meant the front door", "el6 after all") replaces the
  current one: the robot says so and sends `navigation_command`; the behaviour
  re-plans (`navigation_moving -> navigation_planning -> navigation_moving`)
  and the base is not stopped in between (the moving server leaves the old goal
  running until the new one replaces it);
- "never mind" / "forget it" ends the trip: it says so politely, stops the base
  and sends `navigation_cancel` (the behaviour waits in the conversation);
- "how long", "how far", "where are we going" are answered at once, from the
  route the planner finds from where the robot is now to where it is going,
  without leaving the state (the speaker is navigation's in `navigation_moving`).
While wandering, a command goes on to planning as before, "never mind" stops
and waits, a question about the trip gets "nowhere in particular" (and, as any
words said to a wandering robot, starts a conversation).

What it says comes from the sentences database (purposes `new_destination`,
`same_destination`, `trip_cancelled`, `trip_how_long`, `trip_how_far`,
`trip_where_to`, `trip_where_is`, `trip_wandering`), with `LOCATION`,
`DISTANCE` and `DURATION` filled in from the map and the route.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from cyborg.base.kinematics import BaseLimits
from cyborg.maps.planner import PlanningError, plan_route
from cyborg.navigation.context import NavigationContext, Outputs
from cyborg.navigation.models import HELP_DESK, Location, Sentence
from cyborg.navigation.reach import RouteCheck
from cyborg.navigation.speech import choose, fill
from cyborg.navigation.trip_talk import (
    CANCEL,
    DOING,
    HOW_FAR,
    HOW_LONG,
    WHERE_TO,
    hear_trip_talk,
)
from cyborg.navigation.understanding import COMMAND, FEEDBACK, INFORMATION, Understanding

CANCEL_EVENT = "navigation_cancel"
"""Sent when the visitor no longer wants the trip; the behaviour leads it to the
conversation, where the robot waits for them."""

SPEED_M_S = BaseLimits().path_speed
"""The speed the base follows a path at: how long the rest of the route takes."""
ARRIVAL_S = 5.0
"""Seconds the base spends beyond distance / speed: slowing down at the goal and
turning to the place's heading. Measured on the default map: the simulated base
arrived 5 to 6 s after `metres / SPEED_M_S` from 20, 25 and 31 m out."""

_ANSWERS = {
    HOW_LONG: "trip_how_long",
    HOW_FAR: "trip_how_far",
    WHERE_TO: "trip_where_to",
    DOING: "trip_where_to",
}


@dataclass(frozen=True, slots=True)
class RouteLeft:
    """What is left of the trip: metres along the planned route, and whether it was
    planned on the map (False: the straight line, the map being unknown)."""

    metres: float
    planned: bool
    eta: float | None = None
    """Seconds left as the base estimates them (Nav2's feedback); None: from the distance."""

    @property
    def seconds(self) -> float:
        if self.eta is not None:
            return self.eta
        return self.metres / SPEED_M_S + ARRIVAL_S


def route_left(
    check: RouteCheck | None, here: tuple[float, float] | None, place: Location
) -> RouteLeft:
    """The route from `here` (None: the base's start) to `place`, planned as the base
    plans it; the straight line when there is no map or no route from here."""
    start = here if here is not None else (check.start if check is not None else (0.0, 0.0))
    straight = RouteLeft(math.dist(start, (place.x, place.y)), planned=False)
    if check is None:
        return straight
    try:
        route = plan_route(check.grid, start, (place.x, place.y))
    except PlanningError:
        return straight
    return RouteLeft(route.length_m, planned=True)


def distance_words(metres: float) -> str:
    """A distance as a guide says it: "a few metres", "about 15 metres"."""
    if metres < 3.0:
        return "just a few metres"
    step = 1 if metres < 10 else 5
    return f"about {max(step, round(metres / step) * step)} metres"


def duration_words(seconds: float) -> str:
    """A time as a guide says it: "a few seconds", "about 40 seconds", "about 2 minutes"."""
    if seconds < 10.0:
        return "a few seconds"
    if seconds < 55.0:
        return f"about {round(seconds / 10) * 10} seconds"
    minutes = max(1, round(seconds / 60))
    return "about a minute" if minutes == 1 else f"about {minutes} minutes"


class OnTheWay:
    """Answers a visitor during a trip; the node hands it the words it hears in
    `navigation_moving`."""

    def __init__(
        self,
        ctx: NavigationContext,
        out: Outputs,
        sentences: Callable[[], Sequence[Sentence]],
        find_place: Callable[[str], Location | None],
        rng: random.Random,
        *,
        halt: Callable[[], None],
        unreachable: Callable[[Location], str | None],
        route: Callable[[Location], RouteLeft],
    ) -> None:
        self.ctx = ctx
        self.out = out
        self._sentences = sentences
        self._find_place = find_place
        self.rng = rng
        self._halt = halt
        self._unreachable = unreachable
        self._route = route

    def hear(self, text: str, heard: Understanding, changed_to: str | None = None) -> bool:
        """Acts on `text` (read by the place parser as `heard`; `changed_to` is a place
        it names as a change of mind without a request verb, 'I meant el6', 'I need the
        lift'); False when
        the words are not about the trip (the node then treats them as usual)."""
        if heard.intent == COMMAND and heard.place is not None:
            place = self._find_place(heard.place)
            if place is not None:
                return self._new_destination(place, heard.show_way)
        if changed_to is not None and not self.ctx.wander:
            place = self._find_place(changed_to)
            if place is not None:
                return self._new_destination(place, False)
        talk = hear_trip_talk(text)
        if talk == CANCEL:
            self.say("trip_cancelled", self.ctx.target)
            self._halt()
            self.out.emit(CANCEL_EVENT)
            return True
        if self.ctx.wander:
            if talk in _ANSWERS and talk != DOING:  # said so; the conversation then takes them
                self.say("trip_wandering", None)
                return True
            return False  # other words while wandering are the conversation's
        target = self.ctx.target
        other = heard.place is not None and (target is None or heard.place != target.name)
        if talk in _ANSWERS and target is not None and not other:
            self.say(_ANSWERS[talk], target, self._route(target))
            return True
        # 'how far is the cafeteria?' on the way to el6: about the cafeteria (below)
        if heard.intent in (INFORMATION, FEEDBACK) and heard.place is not None:
            return self._about_a_place(heard.intent, heard.place)
        if heard.intent == FEEDBACK and heard.place is None:
            self.say("no_opinion", None)  # 'do you like your job?'
            return True
        if heard.intent in (COMMAND, INFORMATION) and heard.place_text:
            desk = self._find_place(HELP_DESK)  # where they can ask, if the map has one
            self.say("unknown_place" if desk is None else "ask_there", desk)  # "the moon"
            return True
        return False

    def _about_a_place(self, intent: str, name: str) -> bool:
        """'Where is X?' / 'what do you think of X?' on the way: answered walking."""
        place = self._find_place(name)
        if place is None:
            return False
        target = self.ctx.target
        if intent == FEEDBACK:
            self.say("opinion", place)
        elif target is not None and target.name == place.name:
            self.say("trip_where_to", place, self._route(place))
        elif self._unreachable(place) is not None:
            self.say("unreachable", place)
        else:
            self.say("trip_where_is", place, self._route(place))
        return True

    def new_destination(self, place: Location) -> bool:
        """Another destination on the way, not from speech (the dashboard's map): as "no,
        take me to X" is taken. False while wandering (then it is a plain command)."""
        return self._new_destination(place, False)

    def _new_destination(self, place: Location, show_way: bool) -> bool:
        if self.ctx.wander:
            return False  # the node sends the command as before: wandering is idle time
        current = self.ctx.target
        if current is not None and current.name == place.name:
            self.say("same_destination", place, self._route(place))
            return True
        if self._unreachable(place) is not None:
            self.say("unreachable", place)  # and drives on to where it was going
            return True
        self.ctx.commanded = place
        self.ctx.show_way = show_way or self.ctx.guiding  # still leading the visitor
        self.ctx.retargeting = True
        self.say("new_destination", place, self._route(place))
        self.out.emit(COMMAND)
        return True

    def say(self, purpose: str, place: Location | None, left: RouteLeft | None = None) -> str:
        """Say a sentence of `purpose` about `place`, with the route `left` filled in."""
        try:
            sentences = list(self._sentences())
        except Exception:
            sentences = []  # the built-in sentences stand in
        name = place.name if place is not None else None
        text = fill(choose(sentences, purpose, self.ctx.emotion, self.rng), name)
        if left is not None:
            text = text.replace("DISTANCE", distance_words(left.metres))
            text = text.replace("DURATION", duration_words(left.seconds))
        if text:
            self.out.say(text)
        return text
