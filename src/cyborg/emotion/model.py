"""The PAD emotion model of the thesis, free of any middleware.

E = [P, A, D] in [-1, 1]^3. On each feedback dE:

    E_next = clip(E + dE - r * E * |E|, -1, 1)      (element-wise, r = 0.15)

The decay term always points towards 0 and is at most r * |E| (15 % at the
extremes), so a zero feedback shrinks |E| without ever flipping its sign.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

DECAY_RATE = 0.15
"""r of the thesis."""

NEUTRAL = "neutral"

MAX_DELTA = 2.0
"""Largest meaningful feedback component: 2 takes a drive from one end of [-1, 1] to the other."""


class EmotionInputError(ValueError):
    """Feedback or values the model refuses (NaN, infinite, absurd, out of range, unknown)."""


@dataclass(frozen=True, slots=True)
class PAD:
    """A point in pleasure-arousal-dominance space."""

    pleasure: float = 0.0
    arousal: float = 0.0
    dominance: float = 0.0

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.pleasure, self.arousal, self.dominance)

    def __iter__(self) -> Iterator[float]:
        return iter(self.as_tuple())

    def distance(self, other: PAD) -> float:
        return math.dist(self.as_tuple(), other.as_tuple())


@dataclass(frozen=True, slots=True)
class NamedEmotion:
    """A prototype of the table and the radius within which a point carries its name."""

    name: str
    pad: PAD
    threshold: float


def _clip(value: float) -> float:
    return -1.0 if value < -1.0 else 1.0 if value > 1.0 else value


def decay(value: float, rate: float = DECAY_RATE) -> float:
    """One decay step of one component: value - rate * value * |value|."""
    return value - rate * value * abs(value)


def update(current: PAD, delta: PAD, rate: float = DECAY_RATE) -> PAD:
    """The thesis update: add the feedback, subtract the decay of the current value, clip."""
    return PAD(*(_clip(e + d - rate * e * abs(e)) for e, d in zip(current, delta, strict=True)))


def check_delta(values: Sequence[float], max_delta: float = MAX_DELTA) -> PAD:
    """A feedback as a PAD delta, or EmotionInputError saying why it is refused."""
    if len(values) != 3:
        raise EmotionInputError(f"feedback needs 3 values (P, A, D), got {len(values)}")
    for axis, value in zip(("pleasure", "arousal", "dominance"), values, strict=True):
        if not math.isfinite(value):
            raise EmotionInputError(f"delta_{axis} is {value}: not a finite number")
        if abs(value) > max_delta:
            raise EmotionInputError(
                f"delta_{axis} = {value:g} is absurd: a change beyond ±{max_delta:g} "
                "exceeds the whole PAD range"
            )
    return PAD(*(float(v) for v in values))


def check_absolute(values: Sequence[float]) -> PAD:
    """Absolute PAD values, or EmotionInputError when one is not a number in [-1, 1]."""
    if len(values) != 3:
        raise EmotionInputError(f"PAD needs 3 values, got {len(values)}")
    for axis, value in zip(("pleasure", "arousal", "dominance"), values, strict=True):
        if not math.isfinite(value):
            raise EmotionInputError(f"{axis} is {value}: not a finite number")
        if not -1.0 <= value <= 1.0:
            raise EmotionInputError(f"{axis} = {value:g} is outside [-1, 1]")
    return PAD(*(float(v) for v in values))


def classify(point: PAD, emotions: Sequence[NamedEmotion]) -> str:
    """The nearest named emotion whose threshold contains `point`, else `neutral`.

    Ties in distance go to the emotion listed first in the table, so the label
    is a pure function of the point and the table.
    """
    best = NEUTRAL
    best_distance = math.inf
    for emotion in emotions:
        distance = point.distance(emotion.pad)
        if distance <= emotion.threshold and distance < best_distance:
            best, best_distance = emotion.name, distance
    return best
