"""Golden and property tests of the PAD model (digest section 5)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.emotion import model
from cyborg.emotion.model import PAD, EmotionInputError
from cyborg.emotion.table import default_config

unit = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
delta = st.floats(min_value=-2.0, max_value=2.0, allow_nan=False)
pads = st.builds(PAD, unit, unit, unit)
deltas = st.builds(PAD, delta, delta, delta)


def steps_until(start: float, limit: float) -> int:
    pad, count = PAD(start, start, start), 0
    while pad.pleasure > limit:
        pad = model.update(pad, PAD())
        count += 1
        assert count < 1000
    assert pad.arousal == pad.pleasure == pad.dominance
    return count


def test_origin_is_a_fixed_point() -> None:
    assert model.update(PAD(), PAD()) == PAD()


def test_decay_from_one_halves_in_six_updates() -> None:
    assert steps_until(1.0, 0.5) == 6


def test_decay_from_point_two_halves_in_33_updates() -> None:
    assert steps_until(0.2, 0.1) == 33


def test_update_formula_by_hand() -> None:
    out = model.update(PAD(0.5, -0.5, 0.0), PAD(0.1, 0.0, -0.2))
    assert out.pleasure == pytest.approx(0.5 + 0.1 - 0.15 * 0.25)
    assert out.arousal == pytest.approx(-0.5 + 0.15 * 0.25)
    assert out.dominance == pytest.approx(-0.2)


def test_clipped_at_the_bounds() -> None:
    assert model.update(PAD(0.9, -0.9, 0.0), PAD(1.5, -1.5, 0.0)).as_tuple()[:2] == (1.0, -1.0)


def test_prototypes_map_to_their_own_labels() -> None:
    config = default_config()
    for emotion in config.emotions:
        assert model.classify(emotion.pad, config.emotions) == emotion.name


def test_origin_is_neutral() -> None:
    assert model.classify(PAD(), default_config().emotions) == model.NEUTRAL


def test_far_from_every_prototype_is_neutral() -> None:
    assert model.classify(PAD(-1.0, 1.0, 1.0), default_config().emotions) == model.NEUTRAL


def test_ties_go_to_the_first_listed() -> None:
    table = (
        model.NamedEmotion("first", PAD(0.2, 0.0, 0.0), 0.5),
        model.NamedEmotion("second", PAD(-0.2, 0.0, 0.0), 0.5),
    )
    assert model.classify(PAD(), table) == "first"
    assert model.classify(PAD(), tuple(reversed(table))) == "second"


def test_per_emotion_threshold_is_respected() -> None:
    table = (model.NamedEmotion("near", PAD(0.3, 0.0, 0.0), 0.1),)
    assert model.classify(PAD(0.25, 0, 0), table) == "near"
    assert model.classify(PAD(0.15, 0, 0), table) == model.NEUTRAL


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 2.5, -1e9])
def test_bad_feedback_refused_with_reason(bad: float) -> None:
    with pytest.raises(EmotionInputError, match="delta_arousal"):
        model.check_delta((0.0, bad, 0.0))


@pytest.mark.parametrize("bad", [math.nan, 1.01, -3.0])
def test_bad_absolute_values_refused(bad: float) -> None:
    with pytest.raises(EmotionInputError, match="dominance"):
        model.check_absolute((0.0, 0.0, bad))


@settings(max_examples=60, deadline=None)
@given(pads, st.lists(deltas, max_size=40))
def test_pad_stays_in_the_cube(start: PAD, feedback: list[PAD]) -> None:
    pad = start
    for d in feedback:
        pad = model.update(pad, d)
        assert all(-1.0 <= v <= 1.0 for v in pad)


@settings(max_examples=100, deadline=None)
@given(unit)
def test_decay_never_flips_sign_or_grows(value: float) -> None:
    out = model.update(PAD(value, value, value), PAD()).pleasure
    assert abs(out) <= abs(value)
    assert out == 0.0 or math.copysign(1.0, out) == math.copysign(1.0, value)
