"""The planning state: where to go, by the event that led here and the emotion.

The decision table of the thesis (its figure 7.2); dominance
feedback in brackets: a command is obeyed (D--: bossed around); a scheduled
event is kept (D--) unless angry, then a quiet place (D++); the motivator's
`navigation_emotional` picks by emotion: angry / fear / sad -> a quiet place
(D++), bored / curious / unconcerned -> wander (D+), loved / dignified /
neutral / elated -> a crowded place (D++). The thesis's "fear" is `puzzled`
here, the nearest of our emotions in PAD space.

Only places the robot has a route to are chosen by mood; a command or a
scheduled event for a place it cannot get to ends the state without a trip
(a command is answered: it knows the place but cannot get there).
"""

from __future__ import annotations

import math
import random
from collections.abc import Awaitable, Callable, Sequence
from dataclasses import dataclass
from typing import Any

from cyborg.msgs.cyborg_controller import StateMachineResult
from cyborg.navigation.context import NavigationContext, Outputs
from cyborg.navigation.models import Location
from cyborg.node.actions import ServerGoal

COMMAND = "navigation_command"
SCHEDULER = "navigation_scheduler"
SCHEDULERS = (SCHEDULER, "navigation_schedualer")
"""The scheduler's event as cyborg and as the original controller spell it."""
EMOTIONAL = "navigation_emotional"
START_MOVING = "navigation_start_moving"
START_WANDERING = "navigation_start_wandering"

D_PLUS = 0.05
D_PLUS_PLUS = 0.1
D_MINUS_MINUS = -0.1

ALONE_EMOTIONS = frozenset({"angry", "puzzled", "inhibited"})
WANDER_EMOTIONS = frozenset({"bored", "curious", "unconcerned"})
COMPANY_EMOTIONS = frozenset({"loved", "dignified", "neutral", "elated"})

CONFIRMED_ELSEWHERE = frozenset({"navigation_talking", "navigation_moving"})
"""States whose command was already answered: talking says "At once.", the way says
"the cafeteria instead"; a command from any other state (idle, music) is confirmed
by planning, or the visitor who said "take me to el6" hears nothing at all."""
LEAVING = "leaving"
"""The sentences' purpose of the goodbye (the conversation's own: 'I will be around if
you need me. Bye!'), editable with `cyborg sentences` like the rest."""
GOODBYE_WINDOW = 60.0
"""Seconds after the robot last dealt with a visitor (a line heard, a guided trip's
arrival) in which a trip or wander of its own starts with a goodbye: the visitor may
still be standing there. Later, nobody is left to say goodbye to."""

HERE_RADIUS = 1.0
"""metres: a place this close is where the robot already is"""


class NoPlanError(Exception):
    """No plan possible (e.g. a command without a place)."""


@dataclass(frozen=True, slots=True)
class Plan:
    wander: bool
    place: Location | None
    dominance: float
    rule: str


def plan(
    event: str,
    emotion: str,
    *,
    commanded: Location | None,
    scheduled: Location | None,
    places: Sequence[Location],
    here: tuple[float, float] | None,
    rng: random.Random,
    reachable: Callable[[Location], bool] = lambda place: True,
) -> Plan:
    """The plan for `event`; places picked by mood are among the `reachable` ones."""
    if event == COMMAND:
        if commanded is None:
            raise NoPlanError("a command without a place")
        return Plan(False, commanded, D_MINUS_MINUS, "command: the commanded place")
    if event in SCHEDULERS:
        if emotion == "angry":
            return _pick(
                False, places, here, rng, D_PLUS_PLUS, "scheduler, angry: a quiet place", reachable
            )
        if scheduled is None:
            raise NoPlanError("a scheduler event without a place")
        return Plan(False, scheduled, D_MINUS_MINUS, "scheduler: the calendar event's place")
    if event == EMOTIONAL:
        if emotion in ALONE_EMOTIONS:
            return _pick(
                False,
                places,
                here,
                rng,
                D_PLUS_PLUS,
                f"emotional, {emotion}: a quiet place",
                reachable,
            )
        if emotion in WANDER_EMOTIONS:
            return Plan(True, None, D_PLUS, f"emotional, {emotion}: wander")
        return _pick(
            True,
            places,
            here,
            rng,
            D_PLUS_PLUS,
            f"emotional, {emotion}: a crowded place",
            reachable,
        )
    raise NoPlanError(f"planning does not handle the event {event!r}")


def _pick(
    crowded: bool,
    places: Sequence[Location],
    here: tuple[float, float] | None,
    rng: random.Random,
    dominance: float,
    rule: str,
    reachable: Callable[[Location], bool],
) -> Plan:
    """A random reachable place of that crowdedness other than where the robot is; any
    other reachable place if there is none of that kind; wandering if there is none."""
    elsewhere = [p for p in places if here is None or math.dist(here, (p.x, p.y)) > HERE_RADIUS]
    elsewhere = [p for p in elsewhere if reachable(p)]
    kind = [p for p in elsewhere if p.crowded == crowded]
    pool = kind or elsewhere
    if not pool:
        return Plan(True, None, dominance, rule + " (none known: wander)")
    return Plan(False, rng.choice(pool), dominance, rule)


class PlanningServer:
    """The `navigation_planning` action server."""

    def __init__(
        self,
        ctx: NavigationContext,
        out: Outputs,
        places: Callable[[], Sequence[Location]],
        rng: random.Random,
        sleep: Callable[[float], Awaitable[None]],
        handover_timeout: float = 10.0,
        *,
        unreachable: Callable[[Location], str | None] = lambda place: None,
        say: Callable[[str, Location | None], object] = lambda purpose, place: None,
        clock: Callable[[], float] = lambda: 0.0,
        goodbye_window: float = GOODBYE_WINDOW,
    ) -> None:
        self.ctx = ctx
        self.out = out
        self._places = places
        self._unreachable = unreachable
        self._say = say
        self._clock = clock
        self.goodbye_window = goodbye_window
        self.rng = rng
        self._sleep = sleep
        self.handover_timeout = handover_timeout
        self.last_plan: Plan | None = None

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        event = str(getattr(goal.goal, "event", ""))
        previous = str(getattr(goal.goal, "previous_state", ""))
        ctx = self.ctx
        try:
            places = self._places()
            decision = plan(
                event,
                ctx.emotion,
                commanded=ctx.commanded,
                scheduled=ctx.scheduled,
                places=places,
                here=ctx.position,
                rng=self.rng,
                reachable=lambda place: self._unreachable(place) is None,
            )
            why = None if decision.place is None else self._unreachable(decision.place)
        except Exception as exc:  # NoPlanError or an unusable database
            goal.abort(StateMachineResult("aborted", str(exc)), str(exc))
            return None
        if why is not None and decision.place is not None:  # a command or the schedule
            if event == COMMAND:
                self._say("unreachable", decision.place)
            ctx.show_way = False
            reason = f"no route to {decision.place.name}: {why}"
            goal.abort(StateMachineResult("aborted", reason), reason)
            return None
        self.last_plan = decision
        self._speak(event, previous, decision)
        self.out.feedback(0.0, 0.0, decision.dominance)
        ctx.target = decision.place
        ctx.wander = decision.wander
        ctx.guiding = event == COMMAND and ctx.show_way
        ctx.show_way = False
        self.out.emit(START_WANDERING if decision.wander else START_MOVING)
        await self._sleep(self.handover_timeout)
        why = "the controller did not take the plan"
        goal.abort(StateMachineResult("aborted", why), why)
        return None

    def _speak(self, event: str, previous: str, decision: Plan) -> None:
        """What the robot says as a trip starts: planning holds the speaker.

        A visitor's command from idle or music is confirmed ("At once."); a trip or a
        wander of the robot's own (the motivator's or the schedule's) shortly after it
        dealt with a visitor starts with a goodbye, said once: it is leaving them."""
        if event == COMMAND:
            if previous not in CONFIRMED_ELSEWHERE:
                self._say("confirm", decision.place)
            return
        visitor_at = self.ctx.visitor_at
        if visitor_at is not None and self._clock() - visitor_at <= self.goodbye_window:
            self.ctx.visitor_at = None
            self._say(LEAVING, None)
