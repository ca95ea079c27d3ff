"""The motivator's formulas (digest section 6, after Konidaris & Barto), vectorised with numpy.

Drives are the PAD values on [0, 1]: s_i = (E_i + 1) / 2, with priority
p_i = 1 - s_i^2. Applying an event's reward dE moves the drives to
s_i' = (clip(E_i + dE_i) + 1) / 2 (the prediction leaves out the emotion
system's decay: the motivator rates what the event itself gives). Then

    r_i = p_i * (s_i' - s_i)          R = sum_i r_i
    c   = sqrt(saturation) * sum_i (s_i' - s_i)

An event is *eligible* when R > 0 and R > c. The winner is the eligible event
with the largest R; ties go to the lower saturation (the less used), then to
the earlier event. After a decision the winner's saturation rises by its step
and every other event's saturation falls by 0.05, clipped to [0, 1].

Everything takes arrays so a decision over 10,000 events stays well under a
millisecond; the scalar helpers are the same formulas for readers and tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

SATURATION_STEP = 0.33
"""The thesis's saturation step for a chosen event."""
SATURATION_DECREASE = 0.05
"""How much every event not chosen in a decision loses."""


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

    def __len__(self) -> int:
        return int(self.reward.shape[0])


def evaluate(
    pad: tuple[float, float, float] | FloatArray,
    rewards: FloatArray,
    saturations: FloatArray,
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
    return Evaluation(s, priorities, change, r, reward, cost, saturations, eligible)


def choose(evaluation: Evaluation) -> int | None:
    """Index of the winner, or None when no event is eligible."""
    eligible = evaluation.eligible
    if not eligible.any():
        return None
    reward = np.where(eligible, evaluation.reward, -np.inf)
    best = np.flatnonzero(reward == reward.max())
    if best.size == 1:
        return int(best[0])
    sat = evaluation.saturation[best]
    return int(best[np.flatnonzero(sat == sat.min())[0]])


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
