"""The motivator's rule at its boundary: a reward exactly equal to its social cost is not
enough (the thesis's rule is strictly greater), one just above it is."""

from __future__ import annotations

import numpy as np

from cyborg.motivator import formulas

NEUTRAL = (0.0, 0.0, 0.0)
# at PAD 0 every drive is 0.5 and its priority 0.75; a pleasure reward of 0.5 moves the
# pleasure drive by 0.25, so R = 0.75 * 0.25. A saturation of 0.5625 = 0.75^2 makes the
# cost sqrt(0.5625) * 0.25, the same number: every value here is exact in binary.
REWARD = np.array([[0.5, 0.0, 0.0]])
EQUAL = 0.5625


def test_a_reward_equal_to_its_cost_is_not_chosen() -> None:
    ev = formulas.evaluate(NEUTRAL, REWARD, np.array([EQUAL]))
    assert ev.reward[0] == ev.cost[0] == 0.1875
    assert not ev.eligible[0]
    assert formulas.choose(ev) is None


def test_a_reward_just_above_its_cost_is_chosen() -> None:
    ev = formulas.evaluate(NEUTRAL, REWARD, np.array([np.nextafter(EQUAL, 0.0)]))
    assert ev.reward[0] > ev.cost[0]
    assert ev.eligible[0]
    assert formulas.choose(ev) == 0


def test_a_zero_reward_above_a_negative_cost_is_not_chosen() -> None:
    """R = 0 > c: only 'R > 0' keeps it out (R >= 0 would let it through)."""
    # at PAD (0, -0.5, 0) the priorities are 0.75 and 0.9375: drive changes of -0.3125
    # and +0.25 cancel exactly in R, and their sum is negative, so is the cost
    ev = formulas.evaluate((0.0, -0.5, 0.0), np.array([[-0.625, 0.5, 0.0]]), np.array([0.25]))
    assert ev.reward[0] == 0.0 and ev.cost[0] < 0.0
    assert formulas.choose(ev) is None


def test_a_saturation_update_stays_within_zero_and_one() -> None:
    before = np.array([0.9, 0.02, 0.3])
    after = formulas.update_saturations(before, 0, np.array([0.33] * 3))
    assert after[0] == 1.0  # 0.9 + 0.33 is clipped to the top
    assert after[1] == 0.0  # 0.02 - 0.05 is clipped to the bottom
    assert after[2] == 0.3 - formulas.SATURATION_DECREASE


def test_a_pad_outside_the_cube_is_read_as_its_edge() -> None:
    assert formulas.drives((1.5, -1.5, 0.0)).tolist() == [1.0, 0.0, 0.5]
    rewards, saturations = np.array([[-0.5, 0.5, 0.25]]), np.array([0.25])
    outside = formulas.evaluate((1.5, -1.5, 0.0), rewards, saturations)
    edge = formulas.evaluate((1.0, -1.0, 0.0), rewards, saturations)
    assert outside.drives.tolist() == edge.drives.tolist() == [1.0, 0.0, 0.5]
    assert outside.change.tolist() == edge.change.tolist() == [[-0.25, 0.25, 0.125]]
    assert outside.reward.tolist() == edge.reward.tolist()
    assert outside.cost.tolist() == edge.cost.tolist()


def test_a_reward_past_the_bottom_is_clipped_too() -> None:
    ev = formulas.evaluate((-0.75, 0.0, 0.0), np.array([[-0.5, 0.0, 0.0]]), np.array([0.0]))
    assert ev.change.tolist() == [[-0.125, 0.0, 0.0]]  # -0.75 -> -1.0, not -1.25


def test_each_event_has_its_own_cost() -> None:
    rewards = np.array([[0.5, 0.0, 0.0], [0.125, 0.0, 0.0]])
    ev = formulas.evaluate(NEUTRAL, rewards, np.array([0.25, 0.25]))
    assert len(ev) == 2
    assert ev.cost.tolist() == [0.5 * 0.25, 0.5 * 0.0625]
