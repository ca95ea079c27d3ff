"""The motivator node: makes the robot do things when no module wants control.

It follows `/cyborg_controller/state_change` (the current state is
`to_system_state`) and `/cyborg_controller/emotional_state`, decides every
`period` seconds of node time, and acts only as a module does: the chosen event
goes to `/cyborg_controller/register_event`, its PAD reward to
`/cyborg_controller/emotional_feedback`. Every decision, chosen or not, goes
with its breakdown to `/cyborg_motivator/decision` (std_msgs/String holding the
JSON of `cyborg.motivator.decision`), to the log, to memory and to the database.

It decides at its period only when the decision could come out otherwise than the
last: after a decision in a state without motivational events, not again
until the state changes; after one held back by a wait (a user who spoke, an answer
awaited, the visitor's courtesy rules), not again before every reason to wait has
lapsed. An input that may change either (a state change, speech, the robot speaking
or done speaking, another program's change to the database) makes the next period
decide. Such decisions would only repeat the last, move no saturation and choose
nothing; in the seeded hour they were 1,700 of 1,800.
"""

from __future__ import annotations

import asyncio
import json
import logging
import math
from collections import deque
from typing import Any

from cyborg.behaviour.model import OUTCOME_EVENTS, Behaviour
from cyborg.motivator.behaviour_check import transition_problem
from cyborg.motivator.courtesy import QUESTION_STATE, Courtesy
from cyborg.motivator.decision import LISTED, EventTable, decide
from cyborg.motivator.store import MotivatorStore, MotivatorStoreError, StoredEvent
from cyborg.motivator.writes import GroupedWrites
from cyborg.msgs.cyborg_controller import EmotionalFeedback, EmotionalState, SystemState
from cyborg.msgs.std_msgs import String
from cyborg.names import BEHAVIOUR as BEHAVIOUR_TOPIC
from cyborg.names import (
    CUT,
    DECISION,
    EMOTIONAL_FEEDBACK,
    EMOTIONAL_STATE,
    REGISTER_EVENT,
    SPEAKING,
    SPOKEN,
    STATE_CHANGE,
    TEXT_FROM_SPEECH,
)
from cyborg.node.api import MessageInfo, Node, Subscription, Timer
from cyborg.node.ratelimit import RateLimitedLog

USER_QUIET = 10.0
"""Seconds of quiet after a user spoke before the motivator acts: a user who talks wants
the robot's attention, and the motivator is for when nobody does."""


ANSWER_WAIT = 20.0
"""Seconds the motivator waits after an activity it started ended (a question asked),
so the user has time to answer before the next one. With 6 s a silent
visitor heard three questions a minute; with 20 s it is one every half minute."""

LEAVE_ALONE = 120.0
"""Seconds after a user said goodbye in which the motivator starts no conversation and
asks no question."""
CONVERSATION = "conversation"

REWARD_WAIT = 10.0
"""Seconds the controller may take to act on a chosen event before its reward lapses."""


def behaviour_problem(event: StoredEvent, behaviour: Behaviour) -> str | None:
    """Why the behaviour cannot act on `event` (unknown state, not a transition), or None."""
    return transition_problem(event.state, event.event, behaviour)


class Motivator:
    """Chooses motivational events on `node` from the events in `store`.

    With a `behaviour`, events it cannot act on are reported at start (log and
    `problems`) and left out of every decision. Outcome events (`succeeded`,
    `aborted`, which an old or hand-edited database may hold) are always left
    out, with one warning each: the controller drops them from a module, so
    choosing one would only repeat itself forever.
    """

    def __init__(
        self,
        node: Node,
        store: MotivatorStore,
        period: float = 2.0,
        behaviour: Behaviour | None = None,
        *,
        keep: int = 50,
        listed: int = LISTED,
        user_quiet: float = USER_QUIET,
        answer_wait: float = ANSWER_WAIT,
        leave_alone: float = LEAVE_ALONE,
    ) -> None:
        self.node = node
        self.leave_alone = leave_alone
        self._goodbye_at = -math.inf
        self.user_quiet = user_quiet
        self.answer_wait = answer_wait
        self._last_heard = -math.inf
        self._started: str | None = None
        """The state the controller entered for the motivator's last event."""
        self._offer: tuple[str, float, float | None] | None = None
        """That event, when its activity began and when it ended (None while it runs)."""
        self.courtesy = Courtesy()
        """What the visitor and the robot just did: cool-downs, stays, answered offers."""
        self._ended: tuple[str, float] | None = None
        """That activity, and when it ended (`succeeded`)."""
        self.store = store
        self.behaviour = behaviour
        self.listed = listed
        self.state: str | None = None
        self.pad: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.emotion = "neutral"
        self.decisions: deque[dict[str, Any]] = deque(maxlen=keep)
        self.problems: list[str] = []
        self._pending_reward: tuple[str, EmotionalFeedback, float] | None = None
        self._rl = RateLimitedLog(node.log, first=3, every=100)
        self._writes = GroupedWrites(store)
        self._data_version = -1
        self._outcomes_warned: set[tuple[str, str]] = set()
        self.table = EventTable([])
        self.reload()

        self._event_pub = node.publisher(REGISTER_EVENT, String)
        self._feedback_pub = node.publisher(EMOTIONAL_FEEDBACK, EmotionalFeedback)
        self._decision_pub = node.publisher(DECISION, String)
        self._subs: list[Subscription] = [
            node.subscribe(STATE_CHANGE, SystemState, self._on_state_change),
            node.subscribe(EMOTIONAL_STATE, EmotionalState, self._on_emotional_state),
            node.subscribe(TEXT_FROM_SPEECH, String, self._on_speech),
            node.subscribe(SPEAKING, String, self._on_speaking),
            node.subscribe(SPOKEN, String, self._on_spoken),
            node.subscribe(CUT, String, self._on_spoken),
            node.subscribe(BEHAVIOUR_TOPIC, String, self._on_behaviour),
        ]
        self._quiet_until = -math.inf
        """Node time before which a decision would only repeat the last (inf: until an
        input); -inf: the next period decides."""
        self.skipped = 0
        """Periods that made no decision because it would have repeated the last."""
        self._timer: Timer = node.every(period, self._on_period)
        node.spawn(self._flush_at_shutdown(), name=f"{node.name}:flush")

    # -- events ------------------------------------------------------------------
    def reload(self) -> None:
        """Read the events again (done by itself when another program changed the file)."""
        events = self._without_outcomes(self.store.events())
        self._data_version = self.store.data_version()
        if self.behaviour is not None:
            usable: list[StoredEvent] = []
            self.problems = []
            for event in events:
                problem = behaviour_problem(event, self.behaviour)
                if problem is None:
                    usable.append(event)
                else:
                    self.problems.append(problem)
                    self.node.log.warning("motivational event left out: %s", problem)
            events = usable
        self.table = EventTable(events)
        # the file is the truth now: saturations held for it would undo the other program's
        self._writes.forget_saturations()

    def _on_behaviour(self, msg: String, _info: MessageInfo) -> None:
        """Follow a live change of the controller's behaviour: the events it can act on
        are judged against the new one (revision 0 is the one this motivator was given)."""
        if self.behaviour is None:
            return
        from cyborg.behaviour.change_request import running_behaviour
        from cyborg.behaviour.problems import BehaviourError

        try:
            behaviour = running_behaviour(msg.data)
        except (ValueError, KeyError, TypeError, BehaviourError) as exc:
            self._rl.log(logging.WARNING, "behaviour", "ignored an unreadable behaviour: %s", exc)
            return
        if behaviour is None:
            return
        self.behaviour = behaviour
        self.reload()
        self.node.log.info("following the controller's changed behaviour")

    def _without_outcomes(self, events: list[StoredEvent]) -> list[StoredEvent]:
        kept: list[StoredEvent] = []
        for event in events:
            if event.event not in OUTCOME_EVENTS:
                kept.append(event)
                continue
            key = (event.state, event.event)
            if key not in self._outcomes_warned:
                self._outcomes_warned.add(key)
                self.node.log.warning(
                    "motivational event %s/%s left out: an outcome is raised only by the "
                    "controller (remove it with `cyborg motivator remove %s %s`)",
                    *key,
                    *key,
                )
        return kept

    def check_behaviour(self) -> list[str]:
        """The problems found against the behaviour (empty without one)."""
        return list(self.problems)

    def _maybe_reload(self) -> None:
        try:
            if self.store.data_version() != self._data_version:
                self.node.log.info("motivational events changed on disk: reloading")
                self.reload()
        except MotivatorStoreError as exc:
            self._rl.log(logging.WARNING, "check", "cannot check the motivator database: %s", exc)

    # -- deciding ----------------------------------------------------------------
    def _on_period(self) -> None:
        """A period: decide, unless nothing the decision depends on has changed."""
        if self.node.now() < self._quiet_until and not self._store_changed():
            self.skipped += 1
            return
        self.decide()

    def _store_changed(self) -> bool:
        """Whether another program changed the database (a failing check counts)."""
        try:
            return self.store.data_version() != self._data_version
        except MotivatorStoreError:
            return True

    def _inputs_changed(self) -> None:
        self._quiet_until = -math.inf

    def _wait_lapses(self) -> float:
        """When every reason `_why_wait` has to hold back now will have lapsed, unless an
        input comes first (inf: only an input can end it, e.g. the robot speaking)."""
        ends = [self._last_heard + self.user_quiet]
        if self._ended is not None:
            ends.append(self._ended[1] + self.answer_wait)
        ends.append(self.courtesy.wait_lapses(self.state))
        return max(ends)

    def decide(self) -> dict[str, Any]:
        """Make one decision now, act on it and return its explanation."""
        self._maybe_reload()
        weights = self.courtesy.weights(self.node.now())
        rewards = self.table.rewards
        weighed = rewards.copy()
        for index, name in enumerate(self.table.names):
            if name in weights:
                weighed[index] *= weights[name][0]
        self.table.rewards = weighed  # what the visitor did weighs this decision only
        try:
            decision = decide(
                self.table,
                self.state,
                self.pad,
                emotion=self.emotion,
                stamp=self.node.now(),
                time=self.node.datetime().isoformat(timespec="seconds"),
                listed=self.listed,
                rng=self.node.random,
            )
        finally:
            self.table.rewards = rewards
        explanation = decision.explanation
        if weights:
            explanation["visitor"] = {
                name: {"factor": factor, "why": why} for name, (factor, why) in weights.items()
            }
            chosen = explanation.get("chosen")
            if chosen in weights:
                explanation["reason"] += (
                    f"; its reward is x{weights[chosen][0]:g} because {weights[chosen][1]}"
                )
        why_wait = self._why_wait()
        # held back by a wait, the outcome is the same until it lapses; by leaving the
        # user alone it depends on the winner, which mood and weights move: decide again
        self._quiet_until = -math.inf if why_wait is None else self._wait_lapses()
        if decision.chosen is not None and why_wait is None:
            why_wait = self._why_leave_alone(self.table.names[decision.chosen])
        if decision.chosen is not None and why_wait is not None:
            winner = self.table.names[decision.chosen]
            explanation.update(
                chosen=None,
                reward=None,
                held_back=winner,
                reason=f"held back: {why_wait[0]}; {winner} would have been chosen",
            )
            for candidate in explanation["candidates"]:
                if candidate["verdict"] == "chosen":
                    candidate["verdict"] = f"would win, held back {why_wait[1]}"
            self.decisions.append(explanation)
            self._decision_pub.publish(String(json.dumps(explanation)))
            self._save()  # what a locked file kept back is written all the same
            return explanation  # no choice made: saturations stay as they are
        if decision.chosen is not None:
            name = self.table.names[decision.chosen]
            reward = rewards[decision.chosen]
            self._event_pub.publish(String(name))
            # the reward follows once the controller has taken the event: an event it
            # drops earns nothing, and the new mood cannot overtake the state change
            # (over ROS it otherwise reached navigation before its planning goal)
            self._pending_reward = (
                name,
                EmotionalFeedback(*(float(v) for v in reward)),
                self.node.now() + REWARD_WAIT,
            )
            self.node.log.info(
                "motivator in %s chose %s: %s", self.state, name, explanation["reason"]
            )
        else:
            self.node.log.info(
                "motivator in %s chose nothing: %s", self.state, explanation["reason"]
            )
        if not explanation["candidates_total"]:
            self._quiet_until = math.inf  # nothing to choose from until the state changes
        changed: list[tuple[int, float]] = []
        if explanation["candidates_total"]:
            # saturations move only in decisions that had something to choose from:
            # a long activity in a state without motivational events leaves them be
            changed = self.table.changed_since(self.table.apply(decision.chosen, self.node.now()))
        self.decisions.append(explanation)
        text = json.dumps(explanation)
        self._decision_pub.publish(String(text))
        self._record(changed, explanation, text)
        return explanation

    def _why_wait(self) -> tuple[str, str] | None:
        """(reason, verdict) when the motivator should not act now, else None."""
        now = self.node.now()
        quiet_for = now - self._last_heard
        if quiet_for < self.user_quiet:
            return (
                f"a user spoke {quiet_for:.0f} s ago and the motivator waits for "
                f"{self.user_quiet:g} s of quiet",
                "while the user talks",
            )
        if self._ended is not None and now - self._ended[1] < self.answer_wait:
            activity, at = self._ended
            return (
                f"{activity} ended {now - at:.0f} s ago and the motivator gives the user "
                f"{self.answer_wait:g} s to answer",
                "while the user may answer",
            )
        return self.courtesy.why_wait(self.state, now)

    def _why_leave_alone(self, event: str) -> tuple[str, str] | None:
        """After a goodbye: no conversation started, no question asked, for a while."""
        since = self.node.now() - self._goodbye_at
        approaches = self.state == CONVERSATION or (
            self.behaviour is not None
            and self.state in self.behaviour.states
            and self.behaviour.transitions_of(self.state).get(event) == CONVERSATION
        )
        if since < self.leave_alone and approaches:
            return (
                f"the user said goodbye {since:.0f} s ago and the motivator leaves them "
                f"alone for {self.leave_alone:g} s",
                "while the user is left alone",
            )
        return None

    def _save(self, changed: list[tuple[int, float]] | None = None) -> None:
        """Saturations to the database (with those a locked file kept back), no record."""
        try:
            self._writes.add(changed or ())
        except MotivatorStoreError as exc:
            self._rl.log(logging.WARNING, "record", "saturations kept in memory for now: %s", exc)

    def _record(self, changed: list[tuple[int, float]], explanation: Any, text: str) -> None:
        """Saturations and the decision to the database (grouped in a fast simulation).

        Our own commits leave `data_version` as it is (SQLite counts only other
        connections' commits), so there is nothing to refresh: refreshing here could
        hide another program's change made since the last check."""
        try:
            self._writes.add(changed, explanation, text)
        except MotivatorStoreError as exc:
            self._rl.log(
                logging.WARNING,
                "record",
                "saturations and decision kept in memory only for now: %s",
                exc,
            )

    def flush(self) -> None:
        """Commit the writes held back (at close and when the node shuts down)."""
        try:
            self._writes.flush()
        except MotivatorStoreError as exc:
            self.node.log.warning("motivator: last decisions not recorded: %s", exc)

    async def _flush_at_shutdown(self) -> None:
        try:
            await asyncio.get_running_loop().create_future()
        finally:
            self.flush()

    # -- inputs ------------------------------------------------------------------
    def _on_state_change(self, msg: SystemState, info: MessageInfo) -> None:
        self._inputs_changed()
        self.state = msg.to_system_state or None
        self.courtesy.state_changed(msg.from_system_state, msg.to_system_state, self.node.now())
        self._saturate_requested(msg)
        if self._started is not None and msg.from_system_state == self._started:
            if msg.event == "succeeded":
                self._ended = (self._started, self.node.now())
            self._started = None
            if self._offer is not None:
                offer, began, _ = self._offer
                self._offer = (offer, began, self.node.now())
                self.courtesy.offer_ended(offer, began, self.node.now())
        pending = self._pending_reward
        if pending is None:
            return
        name, feedback, deadline = pending
        if msg.event == name and self.node.now() <= deadline:
            self._pending_reward = None
            self._started = msg.to_system_state
            if msg.from_system_state == QUESTION_STATE != msg.to_system_state:
                # a question's state of its own: an offer the visitor may answer
                self._offer = (name, self.node.now(), None)
            self._feedback_pub.publish(feedback)
        elif self.node.now() > deadline:
            self._pending_reward = None
            self.node.log.info("%s was not taken by the controller: no reward", name)

    def _saturate_requested(self, msg: SystemState) -> None:
        """A question the visitor asked for ('tell me a joke', in a conversation, in idle,
        or on a trip and sent on arrival) saturates as if the motivator had chosen it:
        offering a joke right after one is nagging, whoever started the first."""
        pending = self._pending_reward
        if msg.to_system_state in (QUESTION_STATE, msg.from_system_state) or (
            pending is not None and pending[0] == msg.event
        ):
            return
        for index in self.table.of_state(QUESTION_STATE):
            if self.table.names[int(index)] == msg.event:
                before = self.table.apply(int(index), self.node.now())
                self._save(self.table.changed_since(before))
                self.courtesy.asked_for(msg.event)
                self.node.log.info("%s was asked for: saturated as if chosen", msg.event)
                return

    def _on_speech(self, msg: String, info: MessageInfo) -> None:
        self._inputs_changed()
        if msg.data.strip():
            self._last_heard = self.node.now()
            from cyborg.modules.understanding import default_understander

            intent = default_understander().parse(msg.data).intent
            if intent == "goodbye":
                self._goodbye_at = self._last_heard
            offer, _, ended = self._offer if self._offer is not None else (None, 0.0, None)
            self.courtesy.heard(msg.data, intent, self._last_heard, offer, ended)

    def _on_speaking(self, msg: String, info: MessageInfo) -> None:
        self._inputs_changed()
        self.courtesy.robot_speaking(msg.data, self.node.now())

    def _on_spoken(self, msg: String, info: MessageInfo) -> None:
        self._inputs_changed()
        self.courtesy.robot_done(msg.data, self.node.now())

    def _on_emotional_state(self, msg: EmotionalState, info: MessageInfo) -> None:
        values = (msg.current_pleasure, msg.current_arousal, msg.current_dominance)
        if not all(math.isfinite(v) for v in values):
            self.node.log.warning("emotional state from %s ignored: PAD %s", info.sender, values)
            return
        self.pad = (msg.current_pleasure, msg.current_arousal, msg.current_dominance)
        self.emotion = msg.to_emotional_state

    def close(self) -> None:
        self._timer.cancel()
        self.flush()
        for sub in self._subs:
            sub.close()
        for pub in (self._event_pub, self._feedback_pub, self._decision_pub):
            pub.close()
