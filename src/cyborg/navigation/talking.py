"""The talking state: what the robot says about places (thesis 7.7).

By the event that led here and the emotion:
- `succeeded` (arrived): names the place when it showed a user the way
  ("Here we are, this is the cafeteria"), else gives an opinion by emotion;
- `aborted`: says it is stuck;
- `navigation_feedback`: an opinion, then `navigation_feedback_completed`;
- `navigation_information`: asks whether to show the way; "yes" (or a command
  naming a place) -> "At once." and `navigation_command` with that place;
  "no" or silence -> `navigation_feedback_completed` (back to the conversation);
  something else the robot understands ("tell me a joke", "who are you?") ends the
  offer at once without a word: the visitor moved on, and the conversation, back,
  takes the line (a request is sent again, a question answered);
- `navigation_command`: refused when angry, otherwise "At once." and
  `navigation_command` on to planning.

It never offers or accepts a trip to a place it has no route to (`unreachable`
says why, from the robot's position): it says it knows the place but cannot get
there, and the conversation goes on (or, for a command from elsewhere, the
state ends) without a trip.
"""

from __future__ import annotations

import asyncio
import random
from collections.abc import Awaitable, Callable, Sequence
from typing import Any

from cyborg.msgs.cyborg_controller import StateMachineResult
from cyborg.names import FEEDBACK_COMPLETED
from cyborg.navigation.context import NavigationContext, Outputs
from cyborg.navigation.directions import WHERE, Way, where
from cyborg.navigation.models import Location, Sentence
from cyborg.navigation.speech import choose, fill
from cyborg.navigation.understanding import COMMAND, FEEDBACK, INFORMATION, Understanding
from cyborg.node.actions import ServerGoal


def moved_on(heard: Understanding) -> bool:
    """Whether a line heard during the offer is about something else the robot knows
    (not an answer, not a place): the visitor has moved on, so the robot stops asking."""
    return (
        heard.answer is None
        and heard.event is None
        and heard.intent is not None
        and not heard.intent.startswith("navigation")
    )


class TalkingServer:
    """The `navigation_talking` action server."""

    def __init__(
        self,
        ctx: NavigationContext,
        out: Outputs,
        sentences: Callable[[], Sequence[Sentence]],
        find_place: Callable[[str], Location | None],
        rng: random.Random,
        sleep: Callable[[float], Awaitable[None]],
        *,
        unreachable: Callable[[Location], str | None] = lambda place: None,
        way: Callable[[Location], Way | None] = lambda place: None,
        clock: Callable[[], float] = lambda: 0.0,
        answer_timeout: float = 30.0,
        handover_timeout: float = 10.0,
    ) -> None:
        self.ctx = ctx
        self.out = out
        self._sentences = sentences
        self._find_place = find_place
        self._unreachable = unreachable
        self._way = way
        self._clock = clock
        self.rng = rng
        self._sleep = sleep
        self.answer_timeout = answer_timeout
        self.handover_timeout = handover_timeout

    def say(self, purpose: str, place: Location | None) -> str:
        text = self.sentence(purpose, place)
        if text:
            self.out.say(text)
        return text

    def sentence(self, purpose: str, place: Location | None) -> str:
        """One sentence of `purpose` about `place`, chosen by the emotion (not said)."""
        try:
            sentences = self._sentences()
        except Exception:
            sentences = []  # the built-in sentences stand in
        return fill(
            choose(sentences, purpose, self.ctx.emotion, self.rng), place.name if place else None
        )

    def tell_way(self, place: Location | None, unknown: bool = False, hours: bool = False) -> bool:
        """Say where `place` is from here (distance, side, landmarks) and offer to lead, in
        one utterance; False when the robot is there already (it says so, no offer).
        `unknown`: `place` is the help desk, for a place the robot does not know, and
        the utterance says that first; `hours`: the visitor asked when `place` is open,
        and the utterance first says the robot does not know."""
        first = self.sentence("no_hours", place) if hours else ""
        way = self._way(place) if place is not None else None
        if way is not None and way.here:
            here = self.sentence("ask_here" if unknown else "here", place)
            self.out.say(f"{first} {here}".strip())
            return False
        offer = self.sentence("ask_show_way", place)
        if way is not None:
            told = self.sentence("directions", place).replace(WHERE, where(way))
            offer = f"{told} {offer}" if told else offer
        if unknown:
            offer = f"{self.sentence('ask_there', place)} {offer}".strip()
        self.out.say(f"{first} {offer}".strip())
        return True

    def cannot_reach(self, place: Location | None) -> bool:
        """Whether there is no route to `place`; if so, says so."""
        if place is None or self._unreachable(place) is None:
            return False
        self.say("unreachable", place)
        return True

    async def _hand_over(self, goal: ServerGoal[Any, Any, Any], event: str) -> None:
        """Emit `event` and stay active until the controller preempts us for it."""
        self.out.emit(event)
        await self._sleep(self.handover_timeout)
        why = f"the controller did not take {event}"
        goal.abort(StateMachineResult("aborted", why), why)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        event = str(getattr(goal.goal, "event", ""))
        previous = str(getattr(goal.goal, "previous_state", ""))
        ctx = self.ctx
        if event in ("succeeded", "succeded"):  # the original controller's spelling too
            guiding, ctx.guiding = ctx.guiding, False
            if guiding:  # the visitor it led stands next to it: a goodbye if it leaves
                ctx.visitor_at = self._clock()
            said = self.say("show_way" if guiding else "opinion", ctx.target)
            return StateMachineResult("succeeded", said)
        if event == "aborted":
            ctx.guiding = False
            return StateMachineResult("succeeded", self.say("stuck", ctx.target))
        if event == FEEDBACK:
            self.say("opinion", ctx.topic)
            await self._hand_over(goal, FEEDBACK_COMPLETED)
            return None
        if event == INFORMATION:
            await self._offer_way(goal, ctx.topic)
            return None
        if event == COMMAND:
            if ctx.emotion == "angry":
                self.say("refuse", ctx.commanded)
                if previous == "conversation":
                    await self._hand_over(goal, FEEDBACK_COMPLETED)
                    return None
                return StateMachineResult("succeeded", "refused: angry")
            if self.cannot_reach(ctx.commanded):
                if previous == "conversation":
                    await self._hand_over(goal, FEEDBACK_COMPLETED)
                    return None
                return StateMachineResult("succeeded", "no route: no trip")
            self.say("confirm", ctx.commanded)
            await self._hand_over(goal, COMMAND)
            return None
        why = f"talking has nothing to say after {event!r}"
        goal.abort(StateMachineResult("aborted", why), why)
        return None

    async def _offer_way(self, goal: ServerGoal[Any, Any, Any], place: Location | None) -> None:
        ctx = self.ctx
        while not ctx.answers.empty():
            ctx.answers.get_nowait()  # stale answers of an earlier question
        chosen: Location | None = None
        unknown, ctx.asked_unknown = ctx.asked_unknown, False
        hours, ctx.asked_hours = ctx.asked_hours, False
        for _ in range(3):  # a new 'where is ...' instead of an answer asks again
            if unknown and place is not None and self._unreachable(place) is not None:
                self.say("unknown_place", None)  # no way to the desk either: no offer
                await self._hand_over(goal, FEEDBACK_COMPLETED)
                return
            if self.cannot_reach(place):  # no offer it cannot keep
                await self._hand_over(goal, FEEDBACK_COMPLETED)
                return
            ctx.awaiting_answer = True
            try:
                told = self.tell_way(place, unknown, hours)
                unknown = hours = False  # said once: a new question is about a place it knows
                if not told:  # it is there: nowhere to lead
                    ctx.awaiting_answer = False
                    await self._hand_over(goal, FEEDBACK_COMPLETED)
                    return
                answer = await self._answer()
            finally:
                ctx.awaiting_answer = False
            if answer is None:
                break
            if moved_on(answer):  # no "maybe later": the conversation answers the line
                await self._hand_over(goal, FEEDBACK_COMPLETED)
                return
            named = self._find_place(answer.place) if answer.place is not None else None
            if answer.event == INFORMATION and named is not None:
                place = ctx.topic = named
                continue
            if answer.event == COMMAND and named is not None:
                chosen = named
            elif answer.answer == "yes":
                chosen = place
            break
        if chosen is None:
            self.say("declined", place)
            await self._hand_over(goal, FEEDBACK_COMPLETED)
            return
        if chosen is not place and self.cannot_reach(chosen):  # "take me to Y" instead
            await self._hand_over(goal, FEEDBACK_COMPLETED)
            return
        self.say("confirm", chosen)
        ctx.commanded = chosen
        ctx.show_way = True
        await self._hand_over(goal, COMMAND)

    async def _answer(self) -> Understanding | None:
        """The first line that says yes, no, names a place or moves on; None on silence."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + self.answer_timeout
        while (left := deadline - loop.time()) > 0:
            try:
                heard = await asyncio.wait_for(self.ctx.answers.get(), left)
            except TimeoutError:
                return None
            if heard.answer is not None or heard.event in (COMMAND, INFORMATION):
                return heard
            if moved_on(heard):
                return heard
        return None
