"""Benchmarks of behaviour files: load + validation, without the statechart build."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

from cyborg.behaviour.generate import generate_behaviour_text
from cyborg.behaviour.loader import (
    default_behaviour_path,
    load_behaviour,
    load_behaviour_text,
)
from cyborg.bench.registry import Figure, benchmark


def _median_s(run: Callable[[], object], repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


@benchmark("controller")
def behaviour_load(quick: bool) -> list[Figure]:
    text = generate_behaviour_text(states=1000, transitions_per_state=10)
    repeats = 3 if quick else 15
    big = _median_s(lambda: load_behaviour_text(text, "generated.yaml"), repeats)
    default = default_behaviour_path()
    small = _median_s(lambda: load_behaviour(default), 20 if quick else 200)
    return [
        Figure(
            "controller.behaviour_validate_1000_states_s",
            big,
            "s",
            "YAML + validation + model of 1,000 states / 10,000 transitions (median)",
        ),
        Figure("controller.behaviour_validate_default_ms", small * 1000.0, "ms", "default.yaml"),
    ]
