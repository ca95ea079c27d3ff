"""A trigram language model of the robot's sentences, in ARPA format.

Absolute discounting with back-off (D = 0.5): every word sequence the robot
understands is likely, any other order of its words is possible but unlikely.
Unlike a grammar, an utterance that leaves the sentences (a lead word the list
lacks, a word swallowed by noise) still ends in a hypothesis the parser can read.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable

DISCOUNT = 0.5


def _log10(p: float) -> float:
    return math.log10(max(p, 1e-99))


def arpa(sentences: Iterable[str]) -> str:
    """The ARPA text of a trigram model over `sentences` (words separated by spaces)."""
    grams: list[Counter[tuple[str, ...]]] = [Counter(), Counter(), Counter()]
    for sentence in sentences:
        words = ["<s>", *sentence.split(), "</s>"]
        for n in range(3):
            for i in range(len(words) - n):
                gram = tuple(words[i : i + n + 1])
                if n == 0 and gram == ("<s>",):
                    continue
                grams[n][gram] += 1
    total = sum(grams[0].values())
    uni = {g: c / total for g, c in grams[0].items()}
    uni[("<s>",)] = 0.0
    history: list[Counter[tuple[str, ...]]] = [Counter(), Counter()]
    for n in (1, 2):
        for gram, count in grams[n].items():
            history[n - 1][gram[:-1]] += count

    probs: list[dict[tuple[str, ...], float]] = [uni, {}, {}]
    backoff: list[dict[tuple[str, ...], float]] = [{}, {}, {}]

    def lower(gram: tuple[str, ...]) -> float:
        """P(gram's last word | its shorter history) as the model has it."""
        n = len(gram) - 1
        if n == 0:
            return uni.get(gram, 0.0)
        if gram in probs[n]:
            return probs[n][gram]
        return backoff[n - 1].get(gram[:-1], 1.0) * lower(gram[1:])

    for n in (1, 2):
        seen: dict[tuple[str, ...], list[tuple[str, ...]]] = {}
        for gram in grams[n]:
            seen.setdefault(gram[:-1], []).append(gram)
        for h, continuations in seen.items():
            c_h = history[n - 1][h]
            mass = DISCOUNT * len(continuations) / c_h
            for gram in continuations:
                probs[n][gram] = (grams[n][gram] - DISCOUNT) / c_h + mass * lower(gram[1:])
            numerator = 1.0 - sum(probs[n][g] for g in continuations)
            denominator = 1.0 - sum(lower(g[1:]) for g in continuations)
            backoff[n - 1][h] = numerator / denominator if denominator > 1e-12 else 1.0

    lines = ["\\data\\", *(f"ngram {n + 1}={len(probs[n])}" for n in range(3)), ""]
    for n in range(3):
        lines.append(f"\\{n + 1}-grams:")
        for gram in sorted(probs[n]):
            p = -99.0 if gram == ("<s>",) else _log10(probs[n][gram])
            row = f"{p:.4f}\t{' '.join(gram)}"
            if n < 2 and gram[-1] != "</s>":
                row += f"\t{_log10(backoff[n].get(gram, 1.0)):.4f}"
            lines.append(row)
        lines.append("")
    lines.append("\\end\\")
    return "\n".join(lines) + "\n"
