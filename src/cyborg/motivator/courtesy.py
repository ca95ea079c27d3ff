"""What the motivator remembers of its visitor, so that it does not nag.

The thesis's motivator knew only the mood and the saturations: it asked one question
after another, asked again right after "no", and spoke over its own "I have stopped".
`Courtesy` keeps what the visitor and the robot just did and says, for each
decision, what must wait and how the visitor's answers weigh the rewards:

- a declined offer ("no", or "stop" during it) scales that event's reward by
  `DECLINED_FACTOR` for `MEMORY` seconds; an accepted or enjoyed one ("yes",
  "haha, that was funny" during or just after it) by `LIKED_FACTOR`; one the
  visitor did not take up (silence, talk of something else) by `IGNORED_FACTOR`, so
  the next question is another one; the last offer asked is weighed by
  `JUST_ASKED` besides, so it is not asked next;
- after "stop" or "no" nothing is started for `COOL_DOWN` seconds (after "bye" the
  motivator's `LEAVE_ALONE` rule already keeps it from starting a conversation);
- no question (an event of the conversation) within `AFTER_SPEAKING` seconds of
  the robot's last sentence, nor while it speaks;
- after a trip ends (navigation_talking -> idle) the robot stays `STAY` seconds for
  its visitor before it does anything of its own.

The numbers are our choice (docs/emotion-and-motivator.md says why each).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from cyborg.modules.sentiment import sentiment
from cyborg.modules.stop import is_stop

COOL_DOWN = 30.0
"""Seconds after "stop" or "no" in which the motivator starts nothing."""
AFTER_SPEAKING = 8.0
"""Seconds after the robot's last sentence before it asks a question:
the time a question module gives a visitor to answer it, given to every sentence."""
STAY = 20.0
"""Seconds the robot waits for its visitor after a trip before it acts on its own."""
MEMORY = 300.0
"""Seconds over which a declined, liked or ignored offer's weight fades back to 1."""
DECLINED_FACTOR = 0.3
LIKED_FACTOR = 1.5
IGNORED_FACTOR = 0.6
"""An offer met with silence or talk of something else: asked again later, not next."""
JUST_ASKED = 0.5
"""The last offer's weight is multiplied by this: a liked joke is offered again later,
not next."""
LIKED_AFTER = 10.0
"""Seconds after an activity ended in which praise still counts as liking it."""
ARRIVAL = ("navigation_talking", "idle")
"""The state change that ends a trip: the visitor is standing next to the robot."""
QUESTION_STATE = "conversation"
"""Events chosen in this state are questions to the visitor."""


@dataclass(slots=True)
class Courtesy:
    """The visitor's last answers and the robot's last words, as the motivator saw them."""

    cool_down: float = COOL_DOWN
    after_speaking: float = AFTER_SPEAKING
    stay: float = STAY
    memory: float = MEMORY
    _cooled: tuple[float, str] = (-math.inf, "")
    _spoke_at: float = -math.inf
    _speaking: str = ""
    """The robot's sentence being said ('' when silent)."""
    _arrived_at: float = -math.inf
    _last_offer: str = ""
    _weights: dict[str, tuple[float, float, str]] = field(default_factory=dict)
    """event -> (factor, when, what the visitor did)."""

    # -- what happened -----------------------------------------------------------
    def heard(
        self,
        text: str,
        intent: str | None,
        now: float,
        offer: str | None,
        offer_ended: float | None,
    ) -> None:
        """A visitor's line; `offer` is the motivator's event whose activity is running
        (or ended at `offer_ended`), whose reward the line may weigh."""
        stopped = is_stop(text)
        if stopped or intent == "no":  # 'bye': the motivator's own leave-alone rule
            self._cooled = (now, "stop" if stopped else "no")
        if offer is None:
            return
        running = offer_ended is None
        if running and (stopped or intent == "no"):
            self._weights[offer] = (DECLINED_FACTOR, now, "declined it")
        elif (running and intent == "yes") or (
            (running or now - (offer_ended or now) <= LIKED_AFTER) and sentiment(text).pleasure > 0
        ):
            self._weights[offer] = (LIKED_FACTOR, now, "liked it")

    def offer_ended(self, offer: str, started: float, now: float) -> None:
        """The activity of `offer` (started at `started`) ended: unanswered, it was ignored."""
        self._last_offer = offer
        answered = self._weights.get(offer)
        if answered is None or answered[1] < started:
            self._weights[offer] = (IGNORED_FACTOR, now, "did not take it up")

    def asked_for(self, offer: str) -> None:
        """The visitor asked for `offer` themselves ('tell me a joke'): it is the last
        question asked, so the motivator does not offer it straight after."""
        self._last_offer = offer

    def robot_speaking(self, text: str, now: float) -> None:
        self._speaking = text or " "
        self._spoke_at = now

    def robot_done(self, text: str, now: float) -> None:
        """A sentence spoken or cut (a dropped queued one leaves the current one be)."""
        if text == self._speaking:
            self._speaking = ""
            self._spoke_at = now

    def state_changed(self, source: str, target: str, now: float) -> None:
        if (source, target) == ARRIVAL:
            self._arrived_at = now

    # -- what it means for a decision --------------------------------------------
    def weights(self, now: float) -> dict[str, tuple[float, str]]:
        """event -> (reward factor, why) for the offers the visitor answered lately.

        A weight fades back to 1 over `memory` seconds, so of two offers ignored the
        one ignored longer ago is asked first: the questions take turns."""
        out: dict[str, tuple[float, str]] = {}
        for event, (factor, at, did) in self._weights.items():
            age = now - at
            if age < self.memory:
                weight = factor + (1.0 - factor) * max(0.0, age) / self.memory
                out[event] = (round(weight, 4), f"the visitor {did} {age:.0f} s ago")
        if self._last_offer:
            weight, why = out.get(self._last_offer, (1.0, ""))
            last = "it was the last question asked"
            out[self._last_offer] = (
                round(weight * JUST_ASKED, 4),
                f"{why} and {last}" if why else last,
            )
        return out

    def wait_lapses(self, state: str | None) -> float:
        """When every reason `why_wait` has in `state` will have lapsed, if nothing else
        happens (inf while the robot speaks: its last word ends that wait)."""
        ends = [self._cooled[0] + self.cool_down]
        if state == ARRIVAL[1]:
            ends.append(self._arrived_at + self.stay)
        if state == QUESTION_STATE:
            ends.append(math.inf if self._speaking else self._spoke_at + self.after_speaking)
        return max(ends)

    def why_wait(self, state: str | None, now: float) -> tuple[str, str] | None:
        """(reason, verdict) when nothing may be started in `state` now, else None."""
        at, what = self._cooled
        if now - at < self.cool_down:
            return (
                f"the visitor said {what!r} {now - at:.0f} s ago and the motivator cools "
                f"down for {self.cool_down:g} s",
                f"while cooling down after {what!r}",
            )
        if state == ARRIVAL[1] and now - self._arrived_at < self.stay:
            return (
                f"a trip ended {now - self._arrived_at:.0f} s ago and the robot stays "
                f"{self.stay:g} s with its visitor",
                "while the robot stays with its visitor",
            )
        if state == QUESTION_STATE and (
            self._speaking or now - self._spoke_at < self.after_speaking
        ):
            since = "it is still speaking" if self._speaking else (
                f"it spoke {now - self._spoke_at:.0f} s ago"
            )  # fmt: skip
            return (
                f"{since} and a question waits {self.after_speaking:g} s after the robot's "
                "last sentence",
                "while the robot's words sink in",
            )
        return None
