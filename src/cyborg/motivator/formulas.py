"""The motivator's formulas (after Konidaris & Barto), vectorised with numpy.

Drives are the PAD values on [0, 1]: s_i = (E_i + 1) / 2, with priority
p_i = 1 - s_i^2. Applying an event's reward dE moves the drives to
s_i' = (clip(E_i + dE_i) + 1) / 2 (the prediction leaves out the emotion
system's decay: the motivator rates what the event itself gives). Then

    r_i = p_i * (s_i' - s_i)          R = sum_i r_i
    c   = sqrt(saturation) * sum_i (s_i' - s_i)

An event is *eligible* when R > 0 and R > c (the thesis's rule, untouched by
the mood). The mood then weighs the eligible ones: the *score* is

    score = R * (1 + MOOD_WEIGHT * fit)    fit = cos(E, dE), 0 when E or dE is 0

so an activity that goes the way the robot feels (a cheerful, lively robot and
a lively, cheering activity) counts up to 50% more, one against it up to 50%
less (docs/emotion-and-motivator.md). The winner is the eligible event with the
largest score; ties go to the lower saturation (the less used), then to the one
chosen least recently, then to a seeded random choice (the node's `random`, so a
run repeats under its seed); without a generator, to the earlier event. After
a decision the winner's saturation rises by its step and every other event's
saturation falls by 0.05, clipped to [0, 1].

Everything takes arrays so a decision over 10,000 events stays around a
millisecond; the scalar helpers are the same formulas for readers and tests.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

SATURATION_STEP = 0.33
"""The thesis's saturation step for a chosen event."""
SATURATION_DECREASE = 0.05
"""How much every event not chosen in a decision loses."""
MOOD_WEIGHT = 0.5
"""How much the fit to the current mood scales an eligible event's score (+-50%)."""
TIE = 1e-9
"""Relative difference under which two scores are a tie."""


def drives(pad: tuple[float, float, float] | FloatArray) -> FloatArray:
    """PAD in [-1, 1] -> drives in [0, 1]."""
    return (np.clip(np.asarray(pad, dtype=np.float64), -1.0, 1.0) + 1.0) / 2.0


def drive_priority(s: float | FloatArray) -> FloatArray:
    """p_i(s) = 1 - s^2: a low drive is urgent, a full one is not."""
    return 1.0 - np.square(s)


def cost_priority(saturation: float | FloatArray) -> FloatArray:
    """p_e(s_e) = sqrt(s_e): even a little use costs something."""
    return np.sqrt(saturation)


@dataclass(frozen=True, slots=True)
class Evaluation:
    """Every quantity of one decision, one row per candidate event."""

    drives: FloatArray
    """(3,) the drives now."""
    priorities: FloatArray
    """(3,) p_i of the drives now."""
    change: FloatArray
    """(n, 3) s_i' - s_i for each event."""
    r: FloatArray
    """(n, 3) per-drive reward r_i."""
    reward: FloatArray
    """(n,) R."""
    cost: FloatArray
    """(n,) c."""
    saturation: FloatArray
    """(n,) the saturations the cost was computed from."""
    eligible: BoolArray
    """(n,) R > 0 and R > c."""
    fit: FloatArray
    """(n,) cos(E, dE): how well each event goes with the mood, in [-1, 1]."""
    score: FloatArray
    """(n,) R * (1 + mood_weight * fit): what ranks the eligible events."""

    def __len__(self) -> int:
        return int(self.reward.shape[0])


def evaluate(
    pad: tuple[float, float, float] | FloatArray,
    rewards: FloatArray,
    saturations: FloatArray,
    mood_weight: float = MOOD_WEIGHT,
) -> Evaluation:
    """Rate each event (rows of `rewards`, PAD deltas) from the current PAD."""
    now = np.clip(np.asarray(pad, dtype=np.float64), -1.0, 1.0)
    s = (now + 1.0) / 2.0
    priorities = drive_priority(s)
    moved = np.add(now, rewards)
    np.clip(moved, -1.0, 1.0, out=moved)
    moved -= now
    change = np.multiply(moved, 0.5, out=moved)  # s_i' - s_i, as (E' - E) / 2
    r = change * priorities
    reward = change @ priorities
    cost = cost_priority(saturations) * change.sum(axis=1)
    eligible = (reward > 0.0) & (reward > cost)
    fit = mood_fit(now, rewards)
    score = reward * (1.0 + mood_weight * fit)
    return Evaluation(s, priorities, change, r, reward, cost, saturations, eligible, fit, score)


def mood_fit(pad: FloatArray, rewards: FloatArray) -> FloatArray:
    """cos(E, dE) per event: 1 when it moves the mood further the way it is, 0 when
    either is zero (a neutral robot, an event that changes nothing)."""
    size = float(np.linalg.norm(pad))
    lengths = np.linalg.norm(rewards, axis=1)
    out = np.zeros(rewards.shape[0], dtype=np.float64)
    if size == 0.0:
        return out
    moving = lengths > 0.0
    out[moving] = (rewards[moving] @ pad) / (lengths[moving] * size)
    return np.clip(out, -1.0, 1.0)


def choose(
    evaluation: Evaluation,
    last_chosen: FloatArray | None = None,
    rng: random.Random | None = None,
) -> int | None:
    """Index of the winner, or None when no event is eligible."""
    return choose_why(evaluation, last_chosen, rng)[0]


def choose_why(
    evaluation: Evaluation,
    last_chosen: FloatArray | None = None,
    rng: random.Random | None = None,
) -> tuple[int | None, str]:
    """(winner or None, how a tie was broken: "" when there was none).

    `last_chosen` holds when each event was last chosen (-inf: never).
    """
    eligible = evaluation.eligible
    if not eligible.any():
        return None, ""
    score = np.where(eligible, evaluation.score, -np.inf)
    top = float(score.max())
    best = np.flatnonzero(score >= top - abs(top) * TIE)
    if best.size == 1:
        return int(best[0]), ""
    tied = best.size
    sat = evaluation.saturation[best]
    best = best[sat == sat.min()]
    if best.size == 1:
        return int(best[0]), f"tie of {tied} on score broken by the lowest saturation"
    if last_chosen is not None:
        when = last_chosen[best]
        least = best[when == when.min()]
        if least.size == 1:
            return int(least[0]), (
                f"tie of {tied} on score and saturation broken by the one chosen least recently"
            )
        best = least
    if rng is None:
        return int(best[0]), f"tie of {tied} broken by the earlier event"
    return int(best[rng.randrange(best.size)]), (
        f"tie of {tied} broken by a seeded random choice among {best.size} "
        f"never or equally recently chosen"
    )


def update_saturations(
    saturations: FloatArray,
    chosen: int | None,
    steps: FloatArray,
    decrease: float = SATURATION_DECREASE,
) -> FloatArray:
    """The saturations after a decision: +step for the chosen, -decrease for every other.

    When nothing was chosen every event loses `decrease`: the thesis lowered
    them only when another event was used, so a state whose events were all
    saturated stayed stuck for ever. (The node applies this only to decisions
    in a state that offers events, so a long activity elsewhere changes nothing.)
    """
    out = saturations - decrease
    if chosen is not None:
        out[chosen] = saturations[chosen] + steps[chosen]
    return np.clip(out, 0.0, 1.0)
