"""Golden and property tests of the motivator's formulas (digest section 6)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cyborg.emotion import model
from cyborg.emotion.model import PAD
from cyborg.motivator import formulas

unit = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
small = st.floats(min_value=-0.3, max_value=0.3, allow_nan=False)
pads = st.tuples(unit, unit, unit)
rewards = st.tuples(small, small, small)
saturation = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)


def one(pad: tuple[float, float, float], reward: tuple[float, float, float], sat: float):
    return formulas.evaluate(pad, np.array([reward]), np.array([sat]))


def test_drive_and_priority_values() -> None:
    assert formulas.drives((-1.0, 0.0, 1.0)).tolist() == [0.0, 0.5, 1.0]
    assert formulas.drive_priority(np.array([0.0, 0.5, 1.0])).tolist() == [1.0, 0.75, 0.0]
    assert formulas.cost_priority(0.25) == pytest.approx(0.5)


def test_thesis_navigation_event_at_neutral() -> None:
    ev = one((0.0, 0.0, 0.0), (0.0, 0.05, -0.01), 0.0)
    assert ev.change[0].tolist() == pytest.approx([0.0, 0.025, -0.005])
    assert ev.r[0].tolist() == pytest.approx([0.0, 0.75 * 0.025, -0.75 * 0.005])
    assert ev.reward[0] == pytest.approx(0.015)
    assert ev.cost[0] == 0.0
    assert formulas.choose(ev) == 0


def test_cost_grows_with_saturation() -> None:
    ev = one((0.0, 0.0, 0.0), (0.0, 0.05, -0.01), 0.64)
    assert ev.cost[0] == pytest.approx(0.8 * 0.02)
    assert ev.reward[0] < ev.cost[0]
    assert formulas.choose(ev) is None


def test_harmful_event_never_wins_although_reward_exceeds_cost() -> None:
    # the digest's example: s_i = 0.9, s_e = 0.5, -0.1 on every drive
    ev = one((0.8, 0.8, 0.8), (-0.2, -0.2, -0.2), 0.5)
    assert ev.reward[0] == pytest.approx(-0.057)
    assert ev.cost[0] == pytest.approx(-0.212, abs=1e-3)
    assert ev.reward[0] > ev.cost[0]
    assert formulas.choose(ev) is None


def test_largest_reward_wins_then_least_saturated() -> None:
    ev = formulas.evaluate(
        (0.0, 0.0, 0.0),
        np.array([[0.01, 0.0, 0.0], [0.05, 0.0, 0.0], [0.05, 0.0, 0.0]]),
        np.array([0.0, 0.2, 0.1]),
    )
    assert formulas.choose(ev) == 2


def test_clipping_limits_the_change() -> None:
    ev = one((0.95, 0.0, 0.0), (0.2, 0.0, 0.0), 0.0)
    assert ev.change[0][0] == pytest.approx(0.025)


def test_saturation_update() -> None:
    out = formulas.update_saturations(np.array([0.9, 0.5, 0.02]), 0, np.array([0.33, 0.33, 0.33]))
    assert out.tolist() == pytest.approx([1.0, 0.45, 0.0])
    out = formulas.update_saturations(np.array([0.9, 0.5]), None, np.array([0.33, 0.33]))
    assert out.tolist() == pytest.approx([0.85, 0.45])


@settings(max_examples=80, deadline=None)
@given(pads, st.lists(st.tuples(rewards, saturation), min_size=1, max_size=8))
def test_never_chooses_reward_not_positive_or_not_above_cost(pad, events) -> None:
    ev = formulas.evaluate(pad, np.array([r for r, _ in events]), np.array([s for _, s in events]))
    chosen = formulas.choose(ev)
    if chosen is None:
        assert not any((ev.reward > 0) & (ev.reward > ev.cost))
        return
    assert ev.reward[chosen] > 0.0
    assert ev.reward[chosen] > ev.cost[chosen]
    assert ev.score[chosen] == ev.score[ev.eligible].max()  # R weighed by the mood fit


@settings(max_examples=40, deadline=None)
@given(
    st.lists(pads, min_size=1, max_size=30),
    st.lists(st.tuples(rewards, saturation, saturation), min_size=1, max_size=6),
)
def test_saturations_stay_in_unit_interval(pad_sequence, events) -> None:
    table = np.array([r for r, _, _ in events])
    sats = np.array([s for _, s, _ in events])
    steps = np.array([step for _, _, step in events])
    for pad in pad_sequence:
        chosen = formulas.choose(formulas.evaluate(pad, table, sats))
        sats = formulas.update_saturations(sats, chosen, steps)
        assert ((sats >= 0.0) & (sats <= 1.0)).all()


@settings(max_examples=15, deadline=None)
@given(pads, rewards, st.floats(min_value=0.05, max_value=1.0))
def test_five_equal_events_never_chosen_twice_in_a_row(start, reward, step) -> None:
    assume(formulas.evaluate(start, np.array([reward]), np.zeros(1)).reward[0] > 1e-6)
    table = np.array([reward] * 5)
    sats, steps = np.zeros(5), np.full(5, step)
    pad, previous, chosen_count = PAD(*start), None, 0
    for _ in range(500):
        chosen = formulas.choose(formulas.evaluate(pad.as_tuple(), table, sats))
        assert chosen is None or chosen != previous
        if chosen is not None:
            chosen_count += 1
            pad = model.update(pad, PAD(*reward))
        sats = formulas.update_saturations(sats, chosen, steps)
        previous = chosen
    assert chosen_count > 0


@settings(max_examples=40, deadline=None)
@given(saturation, pads, st.lists(st.integers(min_value=-1, max_value=2), min_size=21, max_size=21))
def test_unused_event_saturation_returns_to_zero(start, pad, picks) -> None:
    # event 0 is never chosen; others are chosen (or nothing: -1) at random
    sats = np.array([start, 0.5, 0.2, 0.9])
    steps = np.full(4, 0.33)
    history = [start]
    for pick in picks:
        sats = formulas.update_saturations(sats, None if pick < 0 else pick + 1, steps)
        history.append(float(sats[0]))
    assert all(b <= a for a, b in itertools.pairwise(history))
    assert history[-1] == 0.0
