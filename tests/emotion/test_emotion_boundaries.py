"""The emotion model exactly at its boundaries: a point at the threshold distance, a feedback
component at its largest allowed size, absolute values at the edge of [-1, 1]."""

from __future__ import annotations

import math

import pytest

from cyborg.emotion.model import (
    MAX_DELTA,
    NEUTRAL,
    PAD,
    EmotionInputError,
    NamedEmotion,
    check_absolute,
    check_delta,
    classify,
    decay,
    update,
)

# distances that are exact in binary floating point: 0.5 = |(0.3, 0.4, 0) - 0| is not,
# but 0.5 along one axis from 0.25 is.
CALM = NamedEmotion("calm", PAD(0.25, 0.0, 0.0), threshold=0.5)


def test_a_point_exactly_at_the_threshold_distance_carries_the_name() -> None:
    edge = PAD(0.75, 0.0, 0.0)
    assert edge.distance(CALM.pad) == 0.5
    assert classify(edge, [CALM]) == "calm"


def test_a_point_just_beyond_the_threshold_is_neutral() -> None:
    beyond = PAD(math.nextafter(0.75, 1.0), 0.0, 0.0)
    assert beyond.distance(CALM.pad) > 0.5
    assert classify(beyond, [CALM]) == NEUTRAL


def test_a_nearer_emotion_beats_one_exactly_at_its_edge() -> None:
    near = NamedEmotion("near", PAD(0.625, 0.0, 0.0), threshold=0.5)
    assert classify(PAD(0.75, 0.0, 0.0), [CALM, near]) == "near"


@pytest.mark.parametrize("value", [MAX_DELTA, -MAX_DELTA])
def test_a_feedback_exactly_at_the_maximum_is_accepted(value: float) -> None:
    assert MAX_DELTA == 2.0
    assert check_delta([value, 0.0, value]) == PAD(value, 0.0, value)


@pytest.mark.parametrize("value", [math.nextafter(2.0, 3.0), math.nextafter(-2.0, -3.0)])
def test_a_feedback_just_beyond_the_maximum_is_refused(value: float) -> None:
    with pytest.raises(EmotionInputError, match="absurd"):
        check_delta([0.0, value, 0.0])


@pytest.mark.parametrize("value", [1.0, -1.0])
def test_absolute_values_at_the_edge_of_the_cube_are_accepted(value: float) -> None:
    assert check_absolute([value, value, value]) == PAD(value, value, value)


@pytest.mark.parametrize("value", [math.nextafter(1.0, 2.0), math.nextafter(-1.0, -2.0)])
def test_absolute_values_just_outside_the_cube_are_refused(value: float) -> None:
    with pytest.raises(EmotionInputError, match="outside"):
        check_absolute([0.0, 0.0, value])


AXES = ("pleasure", "arousal", "dominance")


@pytest.mark.parametrize("axis", range(3))
def test_a_refused_feedback_names_its_axis_and_why(axis: int) -> None:
    values = [0.0, 0.0, 0.0]
    values[axis] = 2.5
    with pytest.raises(EmotionInputError) as refused:
        check_delta(values)
    assert str(refused.value).startswith(f"delta_{AXES[axis]} = 2.5 is absurd")
    assert str(refused.value).endswith("a change beyond ±2 exceeds the whole PAD range")


@pytest.mark.parametrize("axis", range(3))
def test_a_refused_absolute_value_names_its_axis(axis: int) -> None:
    values = [0.0, 0.0, 0.0]
    values[axis] = math.nan
    with pytest.raises(EmotionInputError, match=f"^{AXES[axis]} is nan: not a finite number$"):
        check_absolute(values)


def test_the_wrong_number_of_values_is_refused_with_the_count() -> None:
    with pytest.raises(EmotionInputError, match=r"feedback needs 3 values \(P, A, D\), got 2"):
        check_delta([0.0, 0.0])
    with pytest.raises(EmotionInputError, match="PAD needs 3 values, got 4"):
        check_absolute([0.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize("value", [1.0, 0.5, -0.2, -1.0])
def test_the_scalar_decay_is_the_update_without_feedback(value: float) -> None:
    assert decay(value) == update(PAD(value, 0.0, 0.0), PAD()).pleasure
    assert decay(value, rate=0.5) == value - 0.5 * value * abs(value)
