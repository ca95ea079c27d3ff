"""The five question modules: each asks, listens for the answer and acts on it.

joke, weather, selfie, simon_says, follower (thesis 10.1). Chosen by the
motivator, a module asks its question ("Would you like to hear a joke?") and
listens on `/text_from_speech` for `answer_time` seconds: yes, or a request for
its own offer ("tell me a joke" to the joke question) -> it does its thing, no ->
a friendly "maybe later", anything else or silence -> it lets the conversation go
on, and the conversation answers what was said (`answer_to`). A visitor who
answers over the question cuts it (barge-in) and is heard all the same. Asked
for by the user ("tell me a joke", heard within `request_window` seconds before
the state began) it acts at once. Each answer
gives emotional feedback (yes pleases, no disappoints a little).

What each does: joke tells a joke from the sentences database (purpose `joke`)
and none twice within a day; weather gives an opinion coloured by the mood;
selfie counts down; simon_says plays a few rounds in text; follower says what
it would do and why it cannot here (no camera). One class; the catalog starts
one node per question.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg import names
from cyborg.errors import CyborgError
from cyborg.modules.intents import Intent
from cyborg.modules.speech import Speaker
from cyborg.modules.understanding import Heard
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    StateMachineAction,
    StateMachineResult,
)
from cyborg.msgs.std_msgs import String
from cyborg.node.actions import ServerGoal
from cyborg.node.api import MessageInfo, Node

QUESTIONS: dict[str, str] = {
    "joke": "Would you like to hear a joke?",
    "weather": "Shall I tell you what I think of the weather?",
    "selfie": "Do you want to take a selfie with me?",
    "simon_says": "Do you want to play Simon says?",
    "follower": "Shall I follow you?",
}
"""Module name -> its line (node `cyborg_<name>`, action `/cyborg_<name>/<name>`)."""

INTENTS = (
    Intent(
        "joke_tell",
        "joke_tell",
        (
            "tell me a joke",
            "do you know any jokes",
            "make me laugh",
            "say something funny",
            "I want to hear a joke",
            "another joke",
        ),
        "tell you a joke",
        cues=("joke", "jokes", "funny", "laugh"),
    ),
    Intent(
        "weather_tell",
        "weather_tell",
        (
            "what is the weather like",
            "how is the weather",
            "is it going to rain",
            "talk about the weather",
            "what is the forecast",
        ),
        "chat about the weather",
        cues=("weather", "forecast", "rain", "raining", "sunny", "temperature"),
    ),
    Intent(
        "selfie_take",
        "selfie_take",
        (
            "take a selfie",
            "let us take a picture together",
            "can we take a photo",
            "take a picture of us",
        ),
        "take a selfie with you",
        cues=("selfie", "photo", "picture", "photograph"),
    ),
    Intent(
        "simon_says_play",
        "simon_says_play",
        ("let us play simon says", "play simon says", "I want to play a game", "play a game"),
        "play Simon says",
        cues=("simon", "game"),
    ),
    Intent(
        "follower_follow",
        "follower_follow",
        ("follow me", "come with me", "walk with me", "can you follow me"),
        "follow you",
        cues=("follow", "following"),
    ),
)
"""What the question modules understand: a request starts the state directly."""


JOKES: tuple[str, ...] = (
    "Why did the robot go on holiday? It needed to recharge its batteries.",
    "What is a robot's favourite music? Heavy metal.",
    "Why was the robot so tired after the trip? It had a hard drive.",
    "How does a robot eat its dinner? In megabytes.",
    "Why did the robot cross the road? It was programmed to.",
    "What do you call a robot that takes the long way round? R2 detour.",
)
"""Jokes used when the sentences database has none (purpose `joke`)."""

WEATHER_OPINIONS: dict[str, str] = {
    "elated": "I love this weather! Everything looks bright today.",
    "loved": "What lovely weather to share with friends like you.",
    "curious": "I wonder what the clouds are doing out there. Weather is fascinating.",
    "dignified": "The weather is perfectly acceptable for a robot of my standing.",
    "angry": "The weather? It is awful. Do not get me started.",
    "bored": "The weather is the same as always. Grey and dull.",
    "inhibited": "The weather makes me want to stay inside today.",
    "puzzled": "I cannot make sense of this weather. Sun, then rain?",
    "unconcerned": "The weather is fine, I suppose. I stay indoors anyway.",
    "neutral": "The weather seems alright today. Not too bad.",
}
SIMON_ROUNDS: tuple[str, ...] = (
    "Simon says: touch your nose.",
    "Simon says: raise your hand.",
    "Clap your hands!",
    "Simon says: clap your hands.",
)
YES_FEEDBACK = (0.1, 0.1, 0.0)
NO_FEEDBACK = (-0.05, 0.0, 0.0)
DAY = 24 * 3600.0


def answer_to(question: str, heard: Heard) -> str | None:
    """How a line answers the question module `question`: 'yes', 'no', or None when it
    is about something else (the conversation answers it once the question is over).

    A request that matches the module's own offer is a yes ('tell me a joke' to 'Would
    you like to hear a joke?'); a request for another activity is not an answer."""
    if heard.intent in ("yes", "no"):
        return heard.intent
    if (heard.intent or "").startswith(f"{question}_"):
        return "yes"
    if heard.answer is not None and heard.intent is None:
        return heard.answer
    return None


class QuestionModule:
    def __init__(
        self,
        node: Node,
        name: str,
        line: str | None = None,
        *,
        home: Path | None = None,
        answer_time: float = 8.0,
        request_window: float = 5.0,
        pause: float = 1.0,
        action: str | None = None,
    ) -> None:
        if line is None and name not in QUESTIONS:
            raise ValueError(f"unknown question module {name!r} (known: {', '.join(QUESTIONS)})")
        if not (math.isfinite(answer_time) and answer_time > 0):
            raise ValueError(f"answer_time must be positive, got {answer_time!r}")
        self.node = node
        self.name = name
        self.line = line if line is not None else QUESTIONS[name]
        self.home = home
        self.answer_time = answer_time
        self.request_window = request_window
        self.pause = pause
        self.asked = 0
        self.answers: list[str] = []
        """'yes', 'no', 'other' or 'none' (silence), one per question asked."""
        self.emotion = "neutral"
        self.told: dict[str, float] = {}
        """Joke text -> when it was last told (seconds of the node clock)."""
        self._heard: list[tuple[float, str]] = []
        self._listening: list[tuple[float, str]] | None = None
        self.speaker = Speaker(node)
        self._feedback = node.publisher(names.EMOTIONAL_FEEDBACK, EmotionalFeedback)
        node.subscribe(names.TEXT_FROM_SPEECH, String, self._on_text)
        node.subscribe(names.EMOTIONAL_STATE, EmotionalState, self._on_emotion)
        self._acts: dict[str, Callable[[], Any]] = {
            "joke": self._joke,
            "weather": self._weather,
            "selfie": self._selfie,
            "simon_says": self._simon_says,
            "follower": self._follower,
        }
        self.action = action or f"/cyborg_{name}/{name}"
        """Its action server (the thesis profile: the original's `/cyborg_conversation/{name}`)."""
        self._server = node.action_server(self.action, StateMachineAction, self.execute)

    # -- inputs ----------------------------------------------------------------
    def _on_text(self, msg: String, info: MessageInfo) -> None:
        text = msg.data.strip()
        if not text:
            return
        self._heard = [*self._heard[-9:], (self.node.now(), text)]
        if self._listening is not None:
            self._listening.append((self.node.now(), text))

    def _on_emotion(self, msg: EmotionalState, info: MessageInfo) -> None:
        if msg.to_emotional_state:
            self.emotion = msg.to_emotional_state

    def _requested(self, since: float) -> bool:
        """Whether the user asked for this module's intent just before the state began."""
        from cyborg.modules.understanding import default_understander

        parser = default_understander()
        wanted = f"{self.name}_"
        return any(
            when >= since and (parser.parse(text).intent or "").startswith(wanted)
            for when, text in self._heard
        )

    async def _answer(self, heard: list[tuple[float, str]]) -> str:
        """'yes', 'no', 'other' (something else was said) or 'none' within `answer_time`
        (`heard` collects what is said from the start of the question on)."""
        from cyborg.modules.understanding import default_understander

        parser = default_understander()
        deadline = self.node.now() + self.answer_time
        try:
            while self.node.now() < deadline:
                while heard:
                    _, text = heard.pop(0)
                    return answer_to(self.name, parser.parse(text)) or "other"
                await self.node.sleep(min(0.2, max(0.01, deadline - self.node.now())))
            return "none"
        finally:
            self._listening = None

    # -- the state -------------------------------------------------------------
    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult:
        entered = self.node.now()
        if not self._requested(entered - self.request_window):
            self.asked += 1
            heard: list[tuple[float, str]] = []
            self._listening = heard  # a quick user answers before the question ends
            spoken = await self.speaker.say_and_wait(self.line)
            if not spoken and not heard:  # cut by a visitor who spoke over it: answered
                self._listening = None
                return StateMachineResult("succeeded", "the question was not confirmed spoken")
            answer = await self._answer(heard)
            self.answers.append(answer)
            if answer == "no":
                self._feedback.publish(EmotionalFeedback(*NO_FEEDBACK))
                await self.speaker.say_and_wait("Okay, maybe later.")
                return StateMachineResult("succeeded", "the user said no")
            if answer != "yes":
                why = "no answer" if answer == "none" else "the user talked about something else"
                return StateMachineResult("succeeded", why)
        self._feedback.publish(EmotionalFeedback(*YES_FEEDBACK))
        act = self._acts.get(self.name)
        if act is None:
            return StateMachineResult("succeeded", self.line)
        done: str = await act()
        return StateMachineResult("succeeded", done)

    # -- what each module does -------------------------------------------------
    def _jokes(self) -> list[str]:
        if self.home is None:
            return list(JOKES)
        from cyborg.navigation.database import NavigationDatabase

        try:
            with NavigationDatabase(self.home / "navigation.db", timeout=1.0) as db:
                stored = [s.text for s in db.sentences("joke")]
        except CyborgError as exc:
            self.node.log.warning("no jokes from the database: %s", exc)
            stored = []
        return stored or list(JOKES)

    def choose_joke(self) -> str:
        """A joke not told within a day (else the one told longest ago)."""
        now = self.node.now()
        jokes = self._jokes()
        fresh = [j for j in jokes if now - self.told.get(j, -math.inf) >= DAY]
        pool = fresh or sorted(jokes, key=lambda j: self.told.get(j, -math.inf))[:1]
        joke = self.node.random.choice(pool)
        self.told[joke] = now
        return joke

    async def _joke(self) -> str:
        joke = self.choose_joke()
        await self.speaker.say_and_wait(joke)
        return f"told a joke: {joke}"

    async def _weather(self) -> str:
        line = WEATHER_OPINIONS.get(self.emotion, WEATHER_OPINIONS["neutral"])
        await self.speaker.say_and_wait(line)
        return f"an opinion of the weather ({self.emotion})"

    async def _selfie(self) -> str:
        for line in ("Smile!", "Three.", "Two.", "One.", "Click! That is a lovely picture."):
            await self.speaker.say_and_wait(line)
        return "took a selfie"

    async def _simon_says(self) -> str:
        await self.speaker.say_and_wait("Let us play. Do what Simon says!")
        for line in SIMON_ROUNDS:
            await self.speaker.say_and_wait(line)
            await self.node.sleep(self.pause)
        await self.speaker.say_and_wait("Well played! That was fun.")
        return f"played {len(SIMON_ROUNDS)} rounds of Simon says"

    async def _follower(self) -> str:
        await self.speaker.say_and_wait(
            "I would follow you around, but I have no camera here to see you, "
            "so I cannot follow anyone. Sorry!"
        )
        return "explained that it cannot follow without a camera"
