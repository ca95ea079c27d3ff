"""Scoring the robot's understanding on a labelled corpus (`tests/data/understanding`).

A corpus file has one utterance a line: `intent<TAB>place<TAB>text` (place empty
when the intent has no place; intent `none` for out-of-scope sentences);
lines starting with '#' are comments.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from cyborg.errors import CyborgError
from cyborg.modules.understanding import Understander
from cyborg.navigation.understanding import NamedPlace

OUT_OF_SCOPE = "none"


@dataclass(frozen=True, slots=True)
class Labelled:
    intent: str
    place: str | None
    text: str


@dataclass
class Score:
    in_scope: int = 0
    intent_right: int = 0
    slots: int = 0
    slots_right: int = 0
    out_of_scope: int = 0
    false_positives: int = 0
    mistakes: list[tuple[str, str, str | None]] = field(default_factory=list)
    """(text, expected, got)."""

    @property
    def intent_accuracy(self) -> float:
        return self.intent_right / self.in_scope if self.in_scope else 0.0

    @property
    def slot_accuracy(self) -> float:
        return self.slots_right / self.slots if self.slots else 0.0

    @property
    def false_positive_rate(self) -> float:
        return self.false_positives / self.out_of_scope if self.out_of_scope else 0.0


def read_corpus(path: Path) -> list[Labelled]:
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise CyborgError(f"cannot read the corpus {path}: {exc.strerror}") from None
    out = []
    for number, line in enumerate(lines, 1):
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split("\t")
        if len(parts) != 3:
            raise CyborgError(f"{path.name}:{number}: expected intent<TAB>place<TAB>text")
        intent, place, text = parts
        out.append(Labelled(intent, place or None, text))
    return out


def score(
    corpus: Iterable[Labelled], places: Iterable[str | NamedPlace], parser: Understander
) -> Score:
    known = list(places)
    result = Score()
    for item in corpus:
        heard = parser.parse(item.text, known)
        if item.intent == OUT_OF_SCOPE:
            result.out_of_scope += 1
            if heard.intent is not None:
                result.false_positives += 1
                result.mistakes.append((item.text, item.intent, heard.intent))
            continue
        result.in_scope += 1
        if heard.intent == item.intent:
            result.intent_right += 1
        else:
            result.mistakes.append((item.text, item.intent, heard.intent))
        if item.place is not None:
            result.slots += 1
            if heard.intent == item.intent and heard.place == item.place:
                result.slots_right += 1
    return result
