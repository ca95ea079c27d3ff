"""The motivational events a new database starts with (the proof-of-concept system).

Rewards are PAD deltas. `navigation_emotional` is the thesis's own (0, +0.05, -0.01).
`music_play` gives a little less at neutral (R 0.011 against 0.015) so that, as
in the thesis's scenario A, the robot first wanders and then plays music. The
five conversation questions shared one reward (0, +0.03, -0.025), so every
choice between them was a tie broken at random; now each has a reward
of its own around it (a joke cheers the robot up a little, Simon says is the
liveliest, the weather the calmest), so the mood and the saturations decide and
the explanation names that. Each keeps the character of the proof-of-concept
system's retuning: R > 0 only while arousal is roughly not above dominance: the conversation
module raises arousal for each line a user says and lowers it while the user
is quiet, so the robot asks its questions in the silences instead of talking
over a user (see docs/demo.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from cyborg.motivator.formulas import SATURATION_STEP


@dataclass(frozen=True, slots=True)
class EventSpec:
    state: str
    event: str
    reward: tuple[float, float, float]
    saturation_step: float = SATURATION_STEP
    description: str = ""


_QUESTION = (0.0, 0.03, -0.025)
"""The questions' common reward of old, kept by `selfie_take`."""

DEFAULT_EVENTS: tuple[EventSpec, ...] = (
    EventSpec(
        "idle",
        "navigation_emotional",
        (0.00, 0.05, -0.01),
        description="move around on its own (thesis reward)",
    ),
    EventSpec("idle", "music_play", (0.02, 0.01, 0.00), description="play some music"),
    EventSpec("conversation", "joke_tell", (0.001, 0.03, -0.025), description="ask for a joke"),
    EventSpec(
        "conversation", "weather_tell", (0.0, 0.029, -0.0245), description="talk about the weather"
    ),
    EventSpec("conversation", "selfie_take", _QUESTION, description="offer a selfie"),
    EventSpec(
        "conversation", "simon_says_play", (0.0, 0.032, -0.0265), description="offer Simon says"
    ),
    EventSpec(
        "conversation", "follower_follow", (0.0, 0.031, -0.0262), description="offer to follow"
    ),
)
