"""The robot's understanding on the labelled corpus (tests/data/understanding).

Accuracy on the test half, which nothing is tuned on; the dev half's figures are
reported too, so an over-fitted parser shows as a gap. Without the corpus (an
installed package, not a source checkout) it yields no figures and logs why.
"""

from __future__ import annotations

import logging
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark

log = logging.getLogger("cyborg.bench.understanding")
CORPUS = Path(__file__).resolve().parents[3] / "tests" / "data" / "understanding"


@benchmark("understanding")
def understanding_bench(quick: bool) -> list[Figure]:
    from cyborg.modules.corpus import read_corpus, score
    from cyborg.modules.understanding import Understander
    from cyborg.navigation.database import NavigationDatabase

    if not (CORPUS / "test.tsv").is_file():
        log.warning("understanding: no corpus at %s (a source checkout has it)", CORPUS)
        return []
    with tempfile.TemporaryDirectory() as folder:
        places = NavigationDatabase(Path(folder) / "navigation.db").locations()
    parser = Understander()
    figures: list[Figure] = []
    for half in ("test", "dev"):
        corpus = read_corpus(CORPUS / f"{half}.tsv")
        started = time.perf_counter()
        result = score(corpus, places, parser)
        per_us = (time.perf_counter() - started) / max(1, len(corpus)) * 1e6
        note = f"{result.in_scope} in scope, {result.out_of_scope} out of scope"
        figures += [
            Figure(
                f"understanding.intent_accuracy_{half}", 100 * result.intent_accuracy, "%", note
            ),
            Figure(
                f"understanding.slot_accuracy_{half}",
                100 * result.slot_accuracy,
                "%",
                f"{result.slots} utterances with a place",
            ),
        ]
        if half == "test":
            figures.append(
                Figure(
                    "understanding.out_of_scope_false_positive_rate",
                    100 * result.false_positive_rate,
                    "%",
                    f"{result.false_positives} of {result.out_of_scope} (test half)",
                )
            )
            figures.append(Figure("understanding.parse_us", per_us, "us", "mean per utterance"))
    return figures
