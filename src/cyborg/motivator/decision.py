"""One motivator decision: the events as arrays, the choice, and its explanation.

The explanation is a plain dict (published as JSON on `/cyborg_motivator/decision`):

- `stamp` (node seconds), `time` (ISO local time), `state` (or null when unknown),
  `emotion`, `pad` [P, A, D], `drives` [s_P, s_A, s_D], `priorities` [p_P, p_A, p_D]
- `chosen`: the event name or null; `reward`: its PAD reward (or null)
- `reason`: one sentence, why the winner won or why nothing was chosen
- `tie_break`: how a tie on score was broken ("" when there was none)
- `mood_weight`: how much the mood fit scales a score (docs/emotion-and-motivator.md)
- `candidates_total`, `eligible_total`: how many events the state offers / could be chosen
- `candidates`: up to `listed` events, the winner first then by falling R, each with
  `event`, `reward` [dP, dA, dD], `change` [s_i' - s_i], `r` [r_P, r_A, r_D], `R`,
  `cost`, `fit` (to the mood), `score` (R scaled by the fit), `saturation` (before),
  `saturation_after`, `eligible`, `verdict`
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from cyborg.motivator import formulas
from cyborg.motivator.formulas import Evaluation, FloatArray
from cyborg.motivator.store import StoredEvent

LISTED = 20
"""Candidates spelled out in an explanation (the counts always cover all of them)."""


class EventTable:
    """The motivational events as arrays; saturations live here between saves."""

    def __init__(self, events: Sequence[StoredEvent]) -> None:
        self.ids = np.array([e.id for e in events], dtype=np.int64)
        self.names = [e.event for e in events]
        self.states = [e.state for e in events]
        self.rewards: FloatArray = np.array([e.reward for e in events], dtype=np.float64)
        self.rewards = self.rewards.reshape(len(events), 3)
        self.saturations: FloatArray = np.array([e.saturation for e in events], dtype=np.float64)
        self.steps: FloatArray = np.array([e.saturation_step for e in events], dtype=np.float64)
        self.last_chosen: FloatArray = np.full(len(events), -np.inf, dtype=np.float64)
        """When each event was last chosen (node seconds, -inf: not since loading)."""
        by_state: dict[str, list[int]] = {}
        for index, state in enumerate(self.states):
            by_state.setdefault(state, []).append(index)
        self._by_state = {s: np.array(ix, dtype=np.int64) for s, ix in by_state.items()}

    def __len__(self) -> int:
        return len(self.names)

    def of_state(self, state: str) -> npt.NDArray[np.int64]:
        return self._by_state.get(state, np.empty(0, dtype=np.int64))

    def apply(self, chosen: int | None, stamp: float = 0.0) -> FloatArray:
        """Update the saturations after a decision; returns the previous ones."""
        if chosen is not None:
            self.last_chosen[chosen] = stamp
        before = self.saturations
        self.saturations = formulas.update_saturations(before, chosen, self.steps)
        return before

    def changed_since(self, before: FloatArray) -> list[tuple[int, float]]:
        """(id, saturation) of the events whose saturation differs from `before`."""
        moved = np.flatnonzero(self.saturations != before)
        return [(int(self.ids[i]), float(self.saturations[i])) for i in moved]


class _Names:
    """Event names of a state's rows, looked up only for the few an explanation shows."""

    def __init__(self, names: list[str], rows: npt.NDArray[np.int64]) -> None:
        self._names = names
        self._rows = rows

    def __getitem__(self, index: int) -> str:
        return self._names[int(self._rows[index])]


@dataclass(frozen=True, slots=True)
class Decision:
    chosen: int | None
    """Index into the table of the winner, or None."""
    explanation: dict[str, Any]


def _rounded(values: Any, digits: int = 4) -> list[float]:
    return [round(float(v), digits) for v in values]


def _verdict(ev: Evaluation, row: int, winner: int | None) -> str:
    if row == winner:
        return "chosen"
    if not ev.reward[row] > 0.0:
        return "no gain: R <= 0"
    if not ev.reward[row] > ev.cost[row]:
        return "too costly: R <= cost"
    if winner is not None and ev.score[row] < ev.score[winner] * (1 - formulas.TIE):
        if ev.reward[row] < ev.reward[winner]:
            return "smaller reward than the winner"
        return "reward as large but fits the mood less than the winner"
    return "same score as the winner, lost the tie break"


def _reason(ev: Evaluation, names: _Names, winner: int | None, eligible: int, tie: str = "") -> str:
    if winner is not None:
        return (
            f"{names[winner]} has the largest score {ev.score[winner]:.4f} "
            f"(R={ev.reward[winner]:.4f}, mood fit {ev.fit[winner]:+.2f}) of {eligible} "
            f"eligible event(s) and R > 0 and "
            f"R > cost={ev.cost[winner]:.4f} (saturation {ev.saturation[winner]:.2f})"
            + (f"; {tie}" if tie else "")
        )
    best = int(np.argmax(ev.reward))
    if not ev.reward[best] > 0.0:
        return (
            f"no event would raise the drives: the best, {names[best]}, has "
            f"R={ev.reward[best]:.4f} <= 0"
        )
    helpful = np.flatnonzero(ev.reward > 0.0)
    top = int(helpful[np.argmax(ev.reward[helpful])])
    return (
        f"every event that would help costs at least what it gives: the best, {names[top]}, "
        f"has R={ev.reward[top]:.4f} <= cost={ev.cost[top]:.4f} "
        f"(saturation {ev.saturation[top]:.2f})"
    )


def decide(
    table: EventTable,
    state: str | None,
    pad: tuple[float, float, float],
    *,
    emotion: str = "",
    stamp: float = 0.0,
    time: str = "",
    listed: int = LISTED,
    rng: random.Random | None = None,
    mood_weight: float = formulas.MOOD_WEIGHT,
) -> Decision:
    """Choose among the events of `state` from `pad`, and say why (nothing is changed)."""
    listed = max(1, listed)
    base: dict[str, Any] = {
        "stamp": stamp,
        "time": time,
        "state": state,
        "emotion": emotion,
        "pad": _rounded(pad),
        "drives": _rounded(formulas.drives(pad)),
        "priorities": _rounded(formulas.drive_priority(formulas.drives(pad))),
        "chosen": None,
        "reward": None,
        "tie_break": "",
        "mood_weight": mood_weight,
        "candidates_total": 0,
        "eligible_total": 0,
        "candidates": [],
    }
    if state is None:
        base["reason"] = "the current state is not known yet (no state_change received)"
        return Decision(None, base)
    rows = table.of_state(state)
    if rows.size == 0:
        base["reason"] = f"no motivational events in state {state!r}"
        return Decision(None, base)
    ev = formulas.evaluate(pad, table.rewards[rows], table.saturations[rows], mood_weight)
    local, tie = formulas.choose_why(ev, table.last_chosen[rows], rng)
    names = _Names(table.names, rows)
    eligible_total = int(ev.eligible.sum())
    order = (
        np.argsort(-ev.score, kind="stable")
        if rows.size <= listed
        else (np.argpartition(-ev.score, listed - 1)[:listed])
    )
    order = order[np.argsort(-ev.score[order], kind="stable")]
    shown = [int(i) for i in order if int(i) != local][: listed - (local is not None)]
    if local is not None:
        shown.insert(0, local)
    after = formulas.update_saturations(ev.saturation[shown], None, table.steps[rows[shown]])
    if local is not None:
        after[0] = min(1.0, ev.saturation[local] + table.steps[rows[local]])
    base.update(
        chosen=None if local is None else names[local],
        reward=None if local is None else _rounded(table.rewards[rows[local]]),
        reason=_reason(ev, names, local, eligible_total, tie),
        tie_break=tie,
        candidates_total=int(rows.size),
        eligible_total=eligible_total,
        candidates=[
            {
                "event": names[i],
                "reward": _rounded(table.rewards[rows[i]]),
                "change": _rounded(ev.change[i], 5),
                "r": _rounded(ev.r[i], 5),
                "R": round(float(ev.reward[i]), 5),
                "cost": round(float(ev.cost[i]), 5),
                "fit": round(float(ev.fit[i]), 4),
                "score": round(float(ev.score[i]), 5),
                "saturation": round(float(ev.saturation[i]), 4),
                "saturation_after": round(float(after[k]), 4),
                "eligible": bool(ev.eligible[i]),
                "verdict": _verdict(ev, i, local),
            }
            for k, i in enumerate(shown)
        ],
    )
    return Decision(None if local is None else int(rows[local]), base)
