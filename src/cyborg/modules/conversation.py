"""The conversation module (`cyborg_conversation`, action `/cyborg_conversation/conversation`).

It is also the detector of conversations: it listens to `/text_from_speech`
and, in `idle`, in `music` or while the robot wanders (`navigation_moving`
with the parameter `/cyborg_navigation/wandering` true), emits
`conversation_detected`. It waits `cue_delay`
seconds first and stays quiet if the state changed meanwhile, because another
module acted on the same words (a command "go to entrance 2" in idle is the
navigation module's `navigation_command`, not a conversation).

Active, it greets a user who greeted it (answers wait `cue_delay` too, so that a
module that took the same words answers them alone), stays while the user keeps talking
and succeeds after `silence` seconds without speech (counted from the last
line heard or from entering the state, whichever is later). The motivator's
questions (joke, weather, ...) return to the conversation, which restarts that
count; so a conversation in which nobody has answered for `give_up` seconds,
across its questions, also succeeds: a robot must not question an empty room
forever.

Understanding (`cyborg.modules.understanding`, one parser for the robot): a
request heard in any state ("tell me a joke", "play some music") is sent at
once as its event (`joke_tell`, `music_play`): the behaviour file decides where
it is valid. In a conversation every sentence gets an answer: a greeting, a
goodbye (the conversation then ends), "what can you do?" (the abilities the
modules declare), thanks, "who are you?", "what are you doing?" and "how are
you?" (from the state, the motivator's last choice and the PAD point:
`cyborg.modules.self_talk`), "how old are you?"; place questions are
navigation's; anything else gets a reply of at most 8 words naming one thing the
robot can do (or, when it carries a feeling, a `pleased` or `hurt` line). Its lines
are sentences of the navigation database (purposes `welcome`, `name`, `age`,
`thanks`, `pleased`, `hurt`, `fallback`, `leaving`), chosen by the node's
seeded `random`. A line heard during a question that was not its answer is
answered once the conversation is back (`_after_question`); a conversation that
falls silent ends with a goodbye (`leaving`).

Stop: "stop", "wait", "be quiet" (see `cyborg.modules.stop`) heard in any state
is sent at once as the event `stop`; the behaviour file leads it back to the
conversation from every state, where the module says that it stopped
(`stopped_line`) and waits for the user.

Emotional feedback: each line heard excites the robot (`heard_feedback`,
arousal up); while nobody speaks it calms down (`quiet_feedback` every
`quiet_period` seconds once the user has been quiet for `quiet_after`). With
the default motivational events the questions (joke, weather, ...) pay off only
while arousal is not above dominance, so the motivator lets a talking user
talk and fills the silences with questions (about 15 s into a silence).
"""

from __future__ import annotations

import json
import math
import random
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from cyborg import names
from cyborg.errors import CyborgError
from cyborg.modules.intents import Intent
from cyborg.modules.questions import QUESTIONS, answer_to
from cyborg.modules.self_talk import ANSWERS, Situation, doing, fallback, feeling, line
from cyborg.modules.sentiment import sentiment
from cyborg.modules.speech import Speaker
from cyborg.modules.stop import STOP_EVENT, is_stop
from cyborg.modules.understanding import Heard, default_understander
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    StateMachineAction,
    StateMachineResult,
    SystemState,
)
from cyborg.msgs.std_msgs import String
from cyborg.names import DECISION, FEEDBACK_COMPLETED, TALKING_STATE, WANDERING
from cyborg.node.actions import ServerGoal
from cyborg.node.api import MessageInfo, Node

INTENTS = (
    Intent(
        "greeting",
        None,
        ("hello", "hi there", "good morning", "hey robot", "nice to meet you"),
        cues=(
            "hello",
            "hi",
            "hey",
            "hiya",
            "greetings",
            "morning",
            "afternoon",
            "evening",
            "howdy",
        ),
    ),
    Intent(
        "goodbye",
        None,
        (
            "bye",
            "goodbye",
            "see you later",
            "I have to go now",
            "that is all thank you",
            "leave me alone",
        ),
        cues=("bye", "goodbye", "farewell", "later", "leave", "see you"),
    ),
    Intent(
        "abilities",
        None,
        (
            "what can you do",
            "help",
            "what are you able to do",
            "how can you help me",
            "what do you do",
        ),
        cues=("help", "abilities", "able", "capable", "can you do$", "you can do$"),
    ),
    Intent(
        "thanks",
        None,
        ("thank you", "thanks", "thanks a lot", "that was great"),
        cues=("thank", "thanks", "cheers"),
    ),
    Intent(
        "name",
        None,
        ("what is your name", "who are you", "tell me about yourself", "are you a robot"),
        cues=("name", "yourself", "are you a robot", "what is your job", "you work here"),
    ),
    Intent(
        "doing",
        None,
        (
            "what are you doing",
            "what are you doing right now",
            "what are you up to",
            "why are you doing that",
            "why did you do that",
        ),
        cues=("what are you doing", "up to$", "why are you", "why did you"),
    ),
    Intent(
        "feeling",
        None,
        (
            "how are you",
            "how are you feeling",
            "how do you feel",
            "are you happy",
            "what is your mood",
        ),
        cues=("how are you", "feel$", "feeling", "mood", "happy$"),
    ),
    Intent(
        "age",
        None,
        ("how old are you", "what is your age", "when were you born"),
        cues=("how old are you", "your age", "you born"),
    ),
    Intent(
        "home",
        None,
        ("where do you live", "where do you sleep", "where do you go at night"),
        cues=("you live", "you sleep", "you stay at night"),
    ),
    Intent(
        "origin",
        None,
        (
            "who made you",
            "who built you",
            "who created you",
            "where do you come from",
            "where are you from",
        ),
        cues=(
            "made you",
            "built you",
            "created you",
            "designed you",
            "you come from",
            "are you from",
            "who owns you",
        ),
    ),
    Intent(
        "body",
        None,
        (
            "what are you made of",
            "what is inside you",
            "what parts do you have",
            "can you see me",
        ),
        cues=("made of", "inside you", "your parts", "parts do you have", "can you see me"),
    ),
)
"""What the conversation module answers by itself."""

CLARIFY_WITH = ("navigation_information", "joke_tell", "music_play")
"""The abilities a clarification may name, one at a time (the full list answers 'what
can you do?')."""
GUIDE_ABILITIES = 2
"""'What can you do?' always names the first this many abilities (taking and telling the
way: the guide's work), then one other."""

EARLY_WINDOW = 5.0
"""Seconds a sentence heard before the controller's first state is kept for it."""

DETECT_IN = frozenset({"idle", "music"})
GREETING = re.compile(r"\b(hello|hi|hey|hiya|good (morning|afternoon|evening)|greetings)\b", re.I)


class ConversationModule:
    def __init__(
        self,
        node: Node,
        *,
        home: Path | None = None,
        silence: float = 30.0,
        give_up: float = 120.0,
        cue_delay: float = 0.2,
        greeting: str | None = None,
        stopped_line: str = "Okay, I have stopped. I am listening.",
        goodbye_line: str = "Goodbye! It was nice talking to you.",
        heard_feedback: tuple[float, float, float] = (0.02, 0.3, 0.0),
        quiet_feedback: tuple[float, float, float] = (0.0, -0.08, 0.0),
        quiet_after: float = 3.0,
        quiet_period: float = 2.0,
        detected_event: str = "conversation_detected",
    ) -> None:
        if not (math.isfinite(silence) and silence > 0):
            raise ValueError(f"conversation silence must be positive, got {silence!r}")
        if not (math.isfinite(give_up) and give_up > 0):
            raise ValueError(f"conversation give_up must be positive, got {give_up!r}")
        self.node = node
        self.home = home
        """The data folder whose sentences database holds the lines (None: the defaults)."""
        self.silence = silence
        self.give_up = give_up
        self.episode_start = -math.inf
        """When the conversation began (re-entries after a question continue it)."""
        self.cue_delay = cue_delay
        self._changes = 0
        """State changes seen: an answer waits `cue_delay` and is dropped if one came."""
        self.detected_event = detected_event
        """What it sends when speech starts a conversation (the thesis profile: the
        original's `conversation_interest`)."""
        self.navigation_cue_delay = max(cue_delay, 1.0)
        self.greeting = greeting
        """A fixed greeting, or None for a varied one (`self_talk.greeting_line`)."""
        self.situation = Situation(state="")
        """What the robot knows of itself, for 'what are you doing?' and 'how are you?'."""
        self.stopped_line = stopped_line
        self.goodbye_line = goodbye_line
        self.stops = 0
        self.understander = default_understander()
        self.answered: list[tuple[str | None, str]] = []
        """(intent, reply) of each sentence answered in a conversation."""
        self._said_goodbye = False
        self._aside: list[tuple[str, str]] = []
        """(question state, line) heard during a question: answered after it."""
        self._early: tuple[float, str] | None = None
        self.poll = 0.5
        self.state = ""
        self.last_heard = -math.inf
        self.last_text = ""
        self.last_sentiment = ""
        """Why the last heard line moved the pleasure as it did (also logged)."""
        self.detected = 0
        self.heard_feedback = heard_feedback
        self.quiet_feedback = quiet_feedback
        self.quiet_after = quiet_after
        self.quiet_period = quiet_period
        self.speaker = Speaker(node)
        self._feedback = node.publisher(names.EMOTIONAL_FEEDBACK, EmotionalFeedback)
        self._events = node.publisher(names.REGISTER_EVENT, String)
        node.subscribe(names.STATE_CHANGE, SystemState, self._on_state)
        node.subscribe(names.EMOTIONAL_STATE, EmotionalState, self._on_emotion)
        node.subscribe(DECISION, String, self._on_decision)
        node.subscribe(names.TEXT_FROM_SPEECH, String, self._on_text)
        self._server = node.action_server(
            "/cyborg_conversation/conversation", StateMachineAction, self.execute
        )

    def _on_state(self, msg: SystemState, info: MessageInfo) -> None:
        first = not self.state
        self._changes += 1
        self.state = msg.to_system_state
        if msg.to_system_state not in ("conversation", *QUESTIONS, TALKING_STATE):
            # a question that led elsewhere ('yes please' to the way offer: a trip) took
            # what was said during it; nothing is left to answer after it
            self._aside = []
        if msg.event in ("succeeded", "succeded") and msg.to_system_state == "conversation":
            # back from a question: the conversation goes on, and so does its reason
            self.situation = replace(self.situation, state=msg.to_system_state)
        elif msg.to_system_state != msg.from_system_state or msg.event == STOP_EVENT:
            self.situation = replace(
                self.situation,
                state=msg.to_system_state,
                previous=msg.from_system_state,
                cause=msg.event,
            )
        early, self._early = self._early, None
        if first and early is not None and self.node.now() - early[0] <= EARLY_WINDOW:
            self._hear(early[1])  # said before the controller's first state: not lost

    def _on_emotion(self, msg: EmotionalState, info: MessageInfo) -> None:
        pad = (msg.current_pleasure, msg.current_arousal, msg.current_dominance)
        if all(math.isfinite(v) for v in pad):
            self.situation = replace(
                self.situation, pad=pad, emotion=msg.to_emotional_state or "neutral"
            )

    def _on_decision(self, msg: String, info: MessageInfo) -> None:
        try:
            decision = json.loads(msg.data)
        except ValueError:
            return  # not ours to judge: the motivator logs its own decisions
        if isinstance(decision, dict) and isinstance(decision.get("chosen"), str):
            self.situation = replace(
                self.situation,
                motive=decision["chosen"],
                motive_emotion=str(decision.get("emotion") or "neutral"),
            )

    def _detecting(self, state: str) -> bool:
        """Speech starts a conversation in idle, in music and while the robot wanders."""
        if state in DETECT_IN:
            return True
        if state != "navigation_moving":
            return False
        try:
            return bool(self.node.get_param(WANDERING, False))
        except Exception as exc:  # a parameter server that is gone must not kill the module
            self.node.log.warning("cannot read %s: %s", WANDERING, exc)
            return False

    def _on_text(self, msg: String, info: MessageInfo) -> None:
        text = msg.data.strip()
        if not text:
            return
        if not self.state:
            self._early = (self.node.now(), text)  # the controller has not started yet
            self.last_heard, self.last_text = self.node.now(), text
            return
        self._hear(text)

    def _hear(self, text: str) -> None:
        self.last_heard = self.node.now()
        self.last_text = text
        if is_stop(text):
            self.stops += 1
            self._events.publish(String(STOP_EVENT))  # at once: the behaviour decides
            return
        heard = self.understander.parse(text)
        if self.state in QUESTIONS or self.state == TALKING_STATE:
            self._aside = [*self._aside[-4:], (self.state, text)]  # see _after_question
        if heard.event is not None and not heard.event.startswith("navigation"):
            self._events.publish(String(heard.event))  # a request, in any state
            return
        if self.state == "conversation":
            self._answer_soon(heard)
        detecting = self._detecting(self.state)
        if detecting or self.state == "conversation":
            felt = sentiment(text)
            p, a, d = self.heard_feedback
            self.last_sentiment = felt.reason(text)
            self.node.log.info("emotional feedback: %s", self.last_sentiment)
            self._feedback.publish(EmotionalFeedback(p + felt.pleasure, a, d))
        if detecting:
            state = self.state
            # a command to go somewhere is navigation's to take first; it reads its
            # database before it acts, so it gets longer (over ROS 0.2 s was too short)
            command = heard.candidate == "navigation_command"
            delay = self.navigation_cue_delay if command else self.cue_delay
            self.node.call_later(delay, lambda: self._cue(state))

    def _answer_soon(self, heard: Heard) -> None:
        """Answer `heard` after `cue_delay`, unless the robot left the conversation
        meanwhile: a module whose event the same words sent ("good morning, can you
        wave?") answers them itself, and the robot does not greet first and wave after."""
        changes = self._changes

        def answer() -> None:
            if self.state == "conversation" and self._changes == changes:
                self._respond(heard)

        self.node.call_later(self.cue_delay, answer)

    def _cue(self, state: str) -> None:
        # someone else took these words into a state of their own ('go to el5'); a
        # state that changed by itself (wandering ended, music ended) leaves them ours
        if not self._detecting(self.state):
            return
        self.detected += 1
        self._events.publish(String(self.detected_event))

    # -- answers -------------------------------------------------------------
    def _abilities(self, few: tuple[str, ...] = ()) -> str:
        """The abilities the intents declare (only those of the intents `few`, if given)."""
        intents = [i for i in self.understander.intents if i.ability and i.name != "stop"]
        chosen = [i for i in intents if i.name in few] or intents
        abilities = [i.ability for i in chosen]
        if len(abilities) < 2:
            return "".join(abilities)
        return ", ".join(abilities[:-1]) + " or " + abilities[-1]

    def _some_abilities(self, rng: random.Random) -> str:
        """The answer to 'what can you do?': the guide's first GUIDE_ABILITIES abilities and
        one other by a seeded choice. The full list of nine was 45 words (about 15 s of
        speech, the kind of speech a visitor tires of); each asking names another one."""
        intents = [i for i in self.understander.intents if i.ability and i.name != "stop"]
        core = [i.ability for i in intents[:GUIDE_ABILITIES]]
        others = [i.ability for i in intents[GUIDE_ABILITIES:]]
        named = [*core, rng.choice(others)] if others else core
        listed = named[0] if len(named) < 2 else ", ".join(named[:-1]) + " or " + named[-1]
        return f"I can {listed}, and more. Just ask!"

    def stored(self, purpose: str) -> list[str]:
        """The sentences the operator keeps for `purpose` (none without a database: the
        defaults are used). Read at each use, so an edit counts at once."""
        if self.home is None:
            return []
        from cyborg.navigation.database import NavigationDatabase

        try:
            with NavigationDatabase(self.home / "navigation.db", timeout=1.0) as db:
                return [s.text for s in db.sentences(purpose)]
        except CyborgError as exc:
            self.node.log.warning("no %s sentences from the database: %s", purpose, exc)
            return []

    def reply(self, heard: Heard) -> str | None:
        """What the conversation says to `heard`; None when another module answers it."""
        intent = heard.intent
        if intent is not None and intent.startswith("navigation"):
            return None  # navigation answers place questions, known places or not
        if intent in ("yes", "no"):
            return "Okay." if intent == "yes" else "Alright, no problem."
        rng = self.node.random
        if intent in ANSWERS:
            return line(ANSWERS[intent], rng, self.stored(ANSWERS[intent]))
        if intent == "goodbye":
            return self.goodbye_line
        if intent == "abilities":
            return self._some_abilities(rng)
        if intent == "doing":
            return doing(self.situation, rng)
        if intent == "feeling":
            return feeling(self.situation, rng)
        if heard.event is not None:
            return None  # a request: its own state answers
        felt = sentiment(heard.text).pleasure
        if felt != 0.0:  # 'haha', 'great', 'you are useless': a feeling, not a request
            mood = "pleased" if felt > 0 else "hurt"
            return line(mood, rng, self.stored(mood))
        abilities = [self._abilities((name,)) for name in CLARIFY_WITH]
        return fallback(abilities, rng, self.stored("fallback"))

    def _respond(self, heard: Heard) -> None:
        text = self.reply(heard)
        if text is None:
            return
        self.answered.append((heard.intent, text))
        if heard.intent == "goodbye":
            self._said_goodbye = True  # said by the waiting loop, which then ends
            return
        self.speaker.say(text)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult:
        entered = self.node.now()
        event = str(getattr(goal.goal, "event", ""))
        if event not in ("succeeded", "succeded") or not math.isfinite(self.episode_start):
            self.episode_start = entered  # back from a question: the same conversation
        self._said_goodbye = False
        aside, self._aside = self._aside, []
        if event in ("succeeded", "succeded", FEEDBACK_COMPLETED):
            self._after_question(aside)
        if event == STOP_EVENT:
            self.node.spawn(self._say_stopped(), name="conversation-stopped")
        elif event == self.detected_event and GREETING.search(self.last_text):
            greeting = self.greeting or line("welcome", self.node.random, self.stored("welcome"))
            self.speaker.say(greeting)
        elif event == self.detected_event and self.node.now() - self.last_heard < 5.0:
            self._respond(self.understander.parse(self.last_text))  # what started it
        calm = self.node.spawn(self._calm_down(), name="conversation-quiet")
        try:
            return await self._wait_for_silence(entered)
        finally:
            calm.cancel()

    def _after_question(self, aside: list[tuple[str, str]]) -> None:
        """Answer what the visitor said during a question that was not its answer
        ('what is your name' during 'Do you want to play Simon says?'): a request is
        sent again (the question's state could not take it), anything else is answered."""
        for question, text in aside:
            heard = self.understander.parse(text)
            if answer_to(question, heard) is not None:
                continue  # the question took it
            if question == TALKING_STATE and (heard.intent or "").startswith("navigation"):
                continue  # a place, a way, a time: navigation's, answered there
            if heard.event is not None and not heard.event.startswith("navigation"):
                self._events.publish(String(heard.event))
                return  # its state answers; the rest is for after it
            self._respond(heard)

    def _say_leaving(self) -> None:
        """Say goodbye when leaving a conversation that fell silent: a robot that turns
        away without a word looks broken to a visitor still standing there. Said as the
        state ends by itself, so it is finished in the next one (text to speech cuts
        only the words of a module that was preempted)."""
        self.speaker.say(line("leaving", self.node.random, self.stored("leaving")))

    async def _say_stopped(self) -> None:
        """Say that it stopped; once more if the words were cut or lost (over ROS the
        line may reach text to speech before the stop that cuts what came before it)."""
        for _ in range(2):
            if await self.speaker.say_and_wait(self.stopped_line, timeout=8.0):
                return

    async def _calm_down(self) -> None:
        while True:
            await self.node.sleep(self.quiet_period)
            if self.node.now() - self.last_heard >= self.quiet_after:
                self._feedback.publish(EmotionalFeedback(*self.quiet_feedback))

    async def _wait_for_silence(self, entered: float) -> StateMachineResult:
        while True:
            if self._said_goodbye:
                await self.speaker.say_and_wait(self.goodbye_line, timeout=30.0)
                return StateMachineResult("succeeded", "the user said goodbye")
            now = self.node.now()
            left = max(entered, self.last_heard) + self.silence - now
            unanswered = max(self.episode_start, self.last_heard) + self.give_up - now
            if left <= 0 or unanswered <= 0:
                self._say_leaving()
                why = (
                    f"{self.silence:g} s of silence"
                    if left <= 0
                    else f"no answer for {self.give_up:g} s: the user has gone"
                )
                return StateMachineResult("succeeded", why)
            await self.node.sleep(min(left, unanswered, self.poll))
