"""A seeded simulated hour of the whole system is deterministic: the same seed twice gives
the same transitions (time, event, states, sender), utterances and emotion changes, and
they are those of the stored reference.

The reference (`tests/data/reference/seeded_hour_seed0.json`) is written by
`python -m cyborg.bench.system_run tests/data/reference/seeded_hour_seed0.json`.
A change meant to alter what the system does (a new default behaviour, other jokes)
writes it again in the same commit, saying so. Since issue 32 a speed-up may too
(what must hold is determinism, not one particular trace), in a commit of its own that
says why the trace changed.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from cyborg.bench.system_run import seeded_trace

REFERENCE = Path(__file__).parent.parent / "data" / "reference" / "seeded_hour_seed0.json"


def first_difference(kind: str, ours: list[Any], reference: list[Any]) -> str | None:
    for i, (a, b) in enumerate(zip(ours, reference, strict=False)):
        if a != b:
            return f"{kind}[{i}]: got {a}, reference {b}"
    if len(ours) != len(reference):
        return f"{kind}: {len(ours)} rows, reference {len(reference)}"
    return None


def test_the_same_seed_twice_gives_the_same_hour() -> None:
    assert seeded_trace(3600.0, seed=0) == seeded_trace(3600.0, seed=0)


def test_seeded_hour_matches_reference() -> None:
    reference = json.loads(REFERENCE.read_text())
    ours = json.loads(json.dumps(seeded_trace(3600.0, seed=0)))  # tuples -> lists as stored
    assert set(ours) == set(reference)
    differences = [
        d for kind in reference if (d := first_difference(kind, ours[kind], reference[kind]))
    ]
    assert differences == []
    assert len(reference["transitions"]) > 200  # the hour was busy (223 since issue 28)
