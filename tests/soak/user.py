"""A seeded random user for the soak: talks, sends events, sets emotions, moves the clock."""

from __future__ import annotations

import datetime as dt
import random
from collections import Counter
from dataclasses import dataclass, field

from cyborg.launch.embedded import EmbeddedLauncher

LINES = [
    "hello",
    "hi there, how are you?",
    "Where is the cafeteria?",
    "where is el6",
    "where can I find entrance 2?",
    "go to the cafeteria",
    "go to entrance 2",
    "take me to el6",
    "yes",
    "no",
    "yes please",
    "no thanks",
    "tell me a joke",
    "what is the weather like?",
    "bye",
    "",
    "asdf qwerty",
    "where is the moon?",
]
EVENTS = [
    "music_play",
    "conversation_detected",
    "conversation_interest",
    "joke_tell",
    "weather_tell",
    "selfie_take",
    "simon_says_play",
    "follower_follow",
    "navigation_command",
    "navigation_emotional",
    "navigation_information",
    "no_such_event",
]
EMOTIONS = [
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
]


@dataclass
class RandomUser:
    """Acts every `mean_gap` simulated seconds on average (exponential gaps)."""

    launcher: EmbeddedLauncher
    seed: int
    mean_gap: float = 45.0
    done: Counter[str] = field(default_factory=Counter)

    def __post_init__(self) -> None:
        self.rng = random.Random(self.seed)

    def act(self) -> None:
        kind = self.rng.choices(
            ["say", "event", "emotion", "time_jump", "quiet"], weights=[50, 20, 10, 5, 15]
        )[0]
        self.done[kind] += 1
        launcher = self.launcher
        if kind == "say":
            launcher.say(self.rng.choice(LINES))
        elif kind == "event":
            launcher.send_event(self.rng.choice(EVENTS))
        elif kind == "emotion":
            launcher.set_emotion(self.rng.choice(EMOTIONS))
        elif kind == "time_jump":  # the operator moves the clock (as `/time 15:29` does)
            now = launcher.system.clock.datetime()
            launcher.set_time(now + dt.timedelta(minutes=self.rng.randint(5, 180)))

    def run(self, seconds: float, on_step: object = None) -> None:
        """Act for `seconds` of simulated (loop) time."""
        loop = self.launcher.system.loop
        end = loop.time() + seconds
        while loop.time() < end:
            gap = min(self.rng.expovariate(1.0 / self.mean_gap), end - loop.time())
            self.launcher.run_for(gap)
            if loop.time() < end:
                self.act()
