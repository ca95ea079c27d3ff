"""Readable renderings of motivator decisions (the JSON of `cyborg.motivator.decision`)."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


def _triple(values: Iterable[float] | None, digits: int = 3) -> str:
    if values is None:
        return "-"
    return "(" + ", ".join(f"{v:+.{digits}f}" for v in values) + ")"


def render_decision(decision: dict[str, Any], *, candidates: int = 5) -> str:
    """A few lines: when, where, the outcome and why, then the leading candidates."""
    head = f"[{decision.get('time') or decision.get('stamp', '')}] state {decision.get('state')}"
    head += f", emotion {decision.get('emotion') or '?'} PAD {_triple(decision.get('pad'), 2)}"
    chosen = decision.get("chosen")
    outcome = (
        f"  chose {chosen} (reward {_triple(decision.get('reward'), 2)})"
        if chosen
        else ("  chose nothing")
    )
    lines = [head, outcome, f"  why: {decision.get('reason', '')}"]
    if decision.get("tie_break"):
        lines.append(f"  tie: {decision['tie_break']}")
    shown = decision.get("candidates", [])[:candidates]
    if shown:
        lines.append(
            f"  {'event':<24} {'R':>8} {'cost':>8} {'fit':>5} {'sat':>5}  {'r_P, r_A, r_D':<27} "
            "verdict"
        )
        for c in shown:
            lines.append(
                f"  {c['event']:<24} {c['R']:>8.4f} {c['cost']:>8.4f} {c.get('fit', 0.0):>+5.2f} "
                f"{c['saturation']:>5.2f}  "
                f"{_triple(c['r'], 4):<27} {c['verdict']}"
            )
    total = decision.get("candidates_total", 0)
    if total > len(shown):
        lines.append(
            f"  ... {total - len(shown)} more of {total} "
            f"({decision.get('eligible_total', 0)} eligible)"
        )
    return "\n".join(lines)


def render_decisions(decisions: Iterable[dict[str, Any]], *, candidates: int = 5) -> str:
    parts = [render_decision(d, candidates=candidates) for d in decisions]
    return "\n\n".join(parts) if parts else "no decisions recorded yet"
