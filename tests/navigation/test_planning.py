"""Every branch of the planning table (event x emotion -> choice, dominance feedback)."""

from __future__ import annotations

import random

import pytest

from cyborg.navigation.models import EMOTIONS, Location
from cyborg.navigation.planning import (
    D_MINUS_MINUS,
    D_PLUS,
    D_PLUS_PLUS,
    NoPlanError,
    plan,
)

CROWDED = [Location(1, "cafeteria", 0, 0, crowded=True), Location(2, "lobby", 10, 0, crowded=True)]
QUIET = [Location(3, "el6", 20, 0), Location(4, "elevator", 30, 0)]
ALL = CROWDED + QUIET
SCHEDULED = Location(5, "meeting room", 40, 0)
COMMANDED = Location(6, "entrance 2", 50, 0)

# (event, emotion) -> (kind of choice, dominance)
EXPECTED: dict[tuple[str, str], tuple[str, float]] = {}
for emotion in EMOTIONS:
    EXPECTED["navigation_command", emotion] = ("commanded", D_MINUS_MINUS)
    EXPECTED["navigation_scheduler", emotion] = (
        ("quiet", D_PLUS_PLUS) if emotion == "angry" else ("scheduled", D_MINUS_MINUS)
    )
    if emotion in ("angry", "puzzled", "inhibited"):
        EXPECTED["navigation_emotional", emotion] = ("quiet", D_PLUS_PLUS)
    elif emotion in ("bored", "curious", "unconcerned"):
        EXPECTED["navigation_emotional", emotion] = ("wander", D_PLUS)
    else:  # loved, dignified, neutral, elated
        EXPECTED["navigation_emotional", emotion] = ("crowded", D_PLUS_PLUS)


def _kind(result_place: Location | None, wander: bool) -> str:
    if wander:
        return "wander"
    assert result_place is not None
    if result_place == COMMANDED:
        return "commanded"
    if result_place == SCHEDULED:
        return "scheduled"
    return "crowded" if result_place.crowded else "quiet"


@pytest.mark.parametrize(("event", "emotion"), sorted(EXPECTED))
def test_table(event: str, emotion: str) -> None:
    decision = plan(
        event,
        emotion,
        commanded=COMMANDED,
        scheduled=SCHEDULED,
        places=ALL,
        here=None,
        rng=random.Random(1),
    )
    assert (_kind(decision.place, decision.wander), decision.dominance) == EXPECTED[event, emotion]


def test_table_covers_every_event_and_emotion() -> None:
    assert len(EXPECTED) == 3 * len(EMOTIONS) == 30


def test_the_place_where_the_robot_is_is_not_chosen() -> None:
    rng = random.Random(3)
    for _ in range(30):
        decision = plan(
            "navigation_emotional",
            "elated",
            commanded=None,
            scheduled=None,
            places=ALL,
            here=(0.2, 0.0),
            rng=rng,
        )
        assert decision.place is not None and decision.place.name == "lobby"


def test_any_place_of_the_kind_can_be_chosen() -> None:
    rng = random.Random(5)
    seen = {
        plan(
            "navigation_emotional",
            "angry",
            commanded=None,
            scheduled=None,
            places=ALL,
            here=None,
            rng=rng,
        ).place.name  # type: ignore[union-attr]
        for _ in range(40)
    }
    assert seen == {"el6", "elevator"}


def test_no_place_of_the_kind_falls_back_to_another_then_to_wandering() -> None:
    decision = plan(
        "navigation_emotional",
        "angry",
        commanded=None,
        scheduled=None,
        places=CROWDED,
        here=None,
        rng=random.Random(0),
    )
    assert decision.place in CROWDED
    decision = plan(
        "navigation_emotional",
        "angry",
        commanded=None,
        scheduled=None,
        places=[],
        here=None,
        rng=random.Random(0),
    )
    assert decision.wander and decision.dominance == D_PLUS_PLUS


@pytest.mark.parametrize(
    ("event", "commanded", "scheduled"),
    [
        ("navigation_command", None, SCHEDULED),
        ("navigation_scheduler", COMMANDED, None),
        ("music_play", COMMANDED, SCHEDULED),
    ],
)
def test_impossible_plans_raise(
    event: str, commanded: Location | None, scheduled: Location | None
) -> None:
    with pytest.raises(NoPlanError):
        plan(
            event,
            "neutral",
            commanded=commanded,
            scheduled=scheduled,
            places=ALL,
            here=None,
            rng=random.Random(0),
        )
