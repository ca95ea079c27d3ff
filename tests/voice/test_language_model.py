"""The trigram model of the robot's sentences is a proper probability model."""

from __future__ import annotations

import math

from cyborg.voice.language_model import arpa


def _read(text: str) -> tuple[dict[tuple[str, ...], float], dict[tuple[str, ...], float]]:
    probs: dict[tuple[str, ...], float] = {}
    backoff: dict[tuple[str, ...], float] = {}
    for line in text.splitlines():
        parts = line.split("\t")
        if len(parts) < 2:
            continue
        gram = tuple(parts[1].split())
        probs[gram] = 10 ** float(parts[0])
        if len(parts) == 3:
            backoff[gram] = 10 ** float(parts[2])
    return probs, backoff


def _p(probs: dict, backoff: dict, gram: tuple[str, ...]) -> float:  # type: ignore[type-arg]
    if gram in probs:
        return probs[gram]
    if len(gram) == 1:
        return 0.0
    return backoff.get(gram[:-1], 1.0) * _p(probs, backoff, gram[1:])


def test_every_history_sums_to_one() -> None:
    sentences = ["where is the cafeteria", "where is el six", "tell me a joke", "go to el six"]
    probs, backoff = _read(arpa(sentences))
    words = [g[0] for g in probs if len(g) == 1 and g[0] != "<s>"]
    histories = {g[:-1] for g in probs if len(g) > 1}
    for history in histories:
        total = sum(_p(probs, backoff, (*history, w)) for w in words)
        assert math.isclose(total, 1.0, rel_tol=1e-3), (history, total)


def test_seen_sentences_are_likelier_than_their_words_shuffled() -> None:
    probs, backoff = _read(arpa(["where is the cafeteria", "tell me a joke"]))

    def logp(sentence: str) -> float:
        words = ["<s>", *sentence.split(), "</s>"]
        return sum(
            math.log(_p(probs, backoff, tuple(words[max(0, i - 2) : i + 1])))
            for i in range(1, len(words))
        )

    assert logp("where is the cafeteria") > logp("the cafeteria is where") + 5
