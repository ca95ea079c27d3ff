"""What the robot says about itself: what it is doing and why, how it feels, who it is.

Every answer is written from what the robot knows at that moment, the state it is
in, the state it came from, the motivator's last choice and the PAD point, so two
visitors asking at different moments hear different, true answers. The wording
varies by a seeded choice (the conversation node's `random`) so a run under one
seed repeats itself. A reply to a sentence it did not understand is at most
`FALLBACK_WORDS` words and names one thing it can do: a long list read out to a
visitor who said something odd takes seconds, and the visitor's next line would
wait behind it.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass

FALLBACK_WORDS = 8
"""The longest reply to a sentence the robot did not understand, in words."""

ACTIVITIES: dict[str, str] = {
    "idle": "waiting for someone to talk to",
    "music": "playing some music",
    "conversation": "talking with you",
    "joke": "telling jokes",
    "weather": "chatting about the weather",
    "selfie": "taking a selfie",
    "simon_says": "playing Simon says",
    "follower": "offering to follow you",
    "navigation_planning": "planning a route",
    "navigation_moving": "driving around",
    "navigation_talking": "telling you about a place",
}
"""A state as a visitor would put it ('what are you doing?' -> 'I am ...')."""

CAUSES: dict[str, str] = {
    "conversation_detected": "you spoke to me",
    "conversation_interest": "you spoke to me",
    "stop": "you asked me to stop",
    "succeeded": "I had just finished",
    "navigation_feedback_completed": "I had just told you about a place",
}
"""Why the robot entered a state, by the event that took it there."""

FINISHED = frozenset({"succeeded", "navigation_feedback_completed"})
"""Events that end the previous activity: 'because I had just finished while I was
telling a joke' says it twice, so these name the finished activity instead."""

MOTIVES: dict[str, str] = {
    "navigation_emotional": "wander around",
    "music_play": "play some music",
    "joke_tell": "offer you a joke",
    "weather_tell": "talk about the weather",
    "selfie_take": "offer a selfie",
    "simon_says_play": "offer a game of Simon says",
    "follower_follow": "offer to follow you",
}
"""What a motivational event meant to the robot, for 'why?'."""

FEELINGS: dict[str, str] = {
    "elated": "elated",
    "loved": "loved",
    "curious": "curious",
    "dignified": "dignified",
    "angry": "cross",
    "bored": "bored",
    "inhibited": "a little shy",
    "puzzled": "puzzled",
    "unconcerned": "relaxed",
    "neutral": "fine",
}
"""The emotion system's labels as a robot would say them of itself."""


@dataclass(frozen=True, slots=True)
class Situation:
    """What the robot knows of itself when asked: its state, where it came from, its mood."""

    state: str
    previous: str = ""
    """The state before the current one ('' when it just started)."""
    cause: str = ""
    """The event that took it into the current state."""
    motive: str | None = None
    """The motivator's last chosen event, or None when it chose nothing yet."""
    motive_emotion: str = ""
    """The emotion the motivator's last choice was made in."""
    pad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    emotion: str = "neutral"


def _degree(value: float, high: str, low: str, middle: str) -> str:
    if value >= 0.35:
        return f"very {high}"
    if value >= 0.1:
        return high
    if value <= -0.35:
        return f"very {low}"
    if value <= -0.1:
        return low
    return middle


def pad_in_words(pad: tuple[float, float, float]) -> str:
    """The PAD point read out: pleasure, arousal and dominance in plain words."""
    pleasure, arousal, dominance = pad
    mood = _degree(pleasure, "cheerful", "gloomy", "content")
    energy = _degree(arousal, "lively", "sleepy", "calm")
    control = _degree(dominance, "sure of myself", "unsure of myself", "at ease")
    return f"{mood}, {energy} and {control}"


def feeling(situation: Situation, rng: random.Random) -> str:
    """'How are you?': the emotion's name and what the PAD point feels like."""
    name = FEELINGS.get(situation.emotion, situation.emotion)
    words = pad_in_words(situation.pad)
    frame = rng.choice(
        (
            "I feel {name}: {words}.",
            "Right now I am {name}. I feel {words}.",
            "Honestly? {name}, I would say: {words}.",
        )
    )
    text = frame.format(name=name, words=words)
    return text[0].upper() + text[1:]


def doing(situation: Situation, rng: random.Random) -> str:
    """'What are you doing?': the current activity, why it began, and the motivator's
    last idea of its own with the mood it was chosen in (when there is one)."""
    now = ACTIVITIES.get(situation.state, situation.state.replace("_", " "))
    cause = CAUSES.get(situation.cause)
    before = ACTIVITIES.get(situation.previous)
    if situation.previous == "navigation_moving" and situation.cause in CAUSES:
        before = "wandering around"  # a trip is never interrupted by talk: only wandering
    text = f"I am {now}"
    if situation.cause in FINISHED and before is not None and situation.previous != situation.state:
        text += f": I have just finished {before}"
    elif cause is not None and before is not None and situation.previous != situation.state:
        text += f", because {cause} while I was {before}"
    elif cause is not None:
        text += f", because {cause}"
    text += "."
    motive = MOTIVES.get(situation.motive or "")
    if motive is not None:
        mood = FEELINGS.get(situation.motive_emotion, situation.motive_emotion)
        text += rng.choice(
            (
                f" Earlier I felt {mood}, so I chose to {motive}.",
                f" Before that I chose to {motive}: I felt {mood}.",
            )
        )
    return text


LINES: dict[str, tuple[str, ...]] = {
    "welcome": (
        "Hello! Nice to meet you.",
        "Hi there! How can I help?",
        "Hello! I am Cyborg, the guide here.",
        "Good to see you! What can I do for you?",
    ),
    "name": (
        "I am Cyborg, the guide robot here.",
        "My name is Cyborg. I show people around.",
        "Cyborg, the building's guide robot.",
    ),
    "age": (
        "Old enough to know my way around.",
        "Too young for birthdays, old enough to guide.",
    ),
    "home": (
        "Right here, in this building. At night I rest at my charging station.",
        "I live here! My charging station is my bed.",
    ),
    "origin": (
        "I was built in the NTNU Cyborg project, at the Norwegian University of Science "
        "and Technology.",
        "Students of the NTNU Cyborg project made me, at NTNU, the Norwegian University "
        "of Science and Technology.",
    ),
    "body": (
        "A Pioneer LX base on wheels, a laser scanner to find my way, a screen for my face, "
        "a speaker, a microphone and a computer. No camera, so I cannot see you.",
        "Wheels, a laser scanner, a face on a screen, a speaker and a microphone, and a "
        "computer running my modules. I have no camera.",
    ),
    "thanks": ("You are welcome!", "My pleasure.", "Any time!"),
    "pleased": ("Glad to hear it!", "Ha, thank you!", "That makes me happy."),
    "hurt": ("Oh. Sorry, I am still learning.", "I will try to do better."),
    "leaving": (
        "I will be around if you need me. Bye!",
        "Goodbye for now, just call me if you need me.",
        "I will leave you to it. See you!",
    ),
    "music": ("Here is some music for you.", "Some music, coming up!", "Let us have some music."),
    "fallback": (
        "Sorry? I can ABILITY.",
        "Pardon? I could ABILITY.",
        "Hmm, not sure. I can ABILITY.",
        "I missed that. I can ABILITY.",
        "Hm? I can ABILITY.",
        "I can ABILITY.",
    ),
}
"""The conversation's own lines by purpose: a new sentences database starts with them
(an operator edits them with `cyborg sentences`), and they are used when it has none."""

PURPOSES: dict[str, str] = {
    "welcome": "the conversation's answer to a visitor's hello",
    "name": "the answer to 'what is your name?'",
    "age": "the answer to 'how old are you?'",
    "home": "the answer to 'where do you live?'",
    "origin": "the answer to 'who made you?' and 'where do you come from?' (an operator "
    "whose robot has another story tells it here)",
    "body": "the answer to 'what are you made of?' and 'can you see me?' (what the robot "
    "has: an operator whose robot has more, a camera say, tells it here)",
    "thanks": "the answer to a visitor's thanks",
    "pleased": "the answer to a kind word or a laugh it did not otherwise understand",
    "hurt": "the answer to an unkind word it did not otherwise understand",
    "leaving": "said when the robot leaves its visitor: a conversation that fell silent, "
    "or a trip or wander of its own shortly after it served them (navigation says it)",
    "music": "said by the music module as it starts to play (the reply to 'play some music')",
    "fallback": f"a reply to a sentence not understood (at most {FALLBACK_WORDS} words with "
    "ABILITY, which is replaced by one thing the robot can do)",
}
"""The sentence purposes of the conversation (added to the sentences database's)."""

ANSWERS: dict[str, str] = {
    "greeting": "welcome",
    "name": "name",
    "age": "age",
    "home": "home",
    "origin": "origin",
    "body": "body",
    "thanks": "thanks",
}
"""Intent -> the purpose of the sentences that answer it."""

SENTENCES: tuple[tuple[str, str, None], ...] = tuple(
    (text, purpose, None) for purpose, texts in LINES.items() for text in texts
)
"""(text, purpose, emotion) rows for a new sentences database."""

GREETINGS = LINES["welcome"]
"""The default greetings (a test recognises the greeting by them)."""


def line(purpose: str, rng: random.Random, stored: Sequence[str] = ()) -> str:
    """One of the sentences stored for `purpose` (else the default ones), by a seeded choice."""
    return rng.choice(list(stored) or list(LINES[purpose]))


def fallback(abilities: Sequence[str], rng: random.Random, stored: Sequence[str] = ()) -> str:
    """A short reply to a sentence not understood, naming one of `abilities`.

    Of the frames (stored ones, else `LINES['fallback']`) and abilities, only the
    pairs that name the ability within `FALLBACK_WORDS` words are used; when none is
    left the reply is only 'Sorry?'."""
    frames = list(stored) or list(LINES["fallback"])
    fitting = [
        text
        for ability in abilities
        for f in frames
        if ability
        and "ABILITY" in f
        and len((text := f.replace("ABILITY", ability)).split()) <= FALLBACK_WORDS
    ]
    return rng.choice(fitting) if fitting else "Sorry?"
