"""How heard words move the robot's pleasure: praise up, insults down.

The score is VADER's compound value (vaderSentiment, a rule-based lexicon that ships in
its wheel): -1 (very negative) to +1 (very positive), 0 for neutral words. The pleasure
delta is `weight * compound`, nothing below `NEUTRAL` in magnitude, so a plain sentence
leaves the pleasure as it is.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

WEIGHT = 0.3
"""Pleasure moved by a line of compound +-1 ("you are wonderful" is +0.57 -> +0.17)."""
NEUTRAL = 0.05
"""VADER's own threshold: |compound| below it is neutral."""
MAX_CHARS = 1000
"""Only the first this many characters are scored, as the understanding reads them: VADER
is linear but slow (a 1 MB line held the loop for seconds)."""


@dataclass(frozen=True, slots=True)
class Sentiment:
    compound: float
    pleasure: float
    """The pleasure delta it gives."""

    def reason(self, text: str) -> str:
        if self.pleasure == 0.0:
            return f"heard {text!r}: neutral (sentiment {self.compound:+.2f}), pleasure unchanged"
        kind = "praise" if self.pleasure > 0 else "an insult"
        return (
            f"heard {text!r} as {kind} (sentiment {self.compound:+.2f}): "
            f"pleasure {self.pleasure:+.3f}"
        )


@lru_cache(maxsize=1)
def _analyzer() -> Any:
    from vaderSentiment.vaderSentiment import SentimentIntensityAnalyzer

    return SentimentIntensityAnalyzer()


def sentiment(text: str, weight: float = WEIGHT) -> Sentiment:
    """The compound score of `text` and the pleasure delta it gives."""
    compound = float(_analyzer().polarity_scores(text[:MAX_CHARS])["compound"])
    pleasure = 0.0 if abs(compound) < NEUTRAL else round(weight * compound, 4)
    return Sentiment(compound, pleasure)
