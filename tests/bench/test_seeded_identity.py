"""A seeded simulated hour of the whole system does exactly what it did before the
speed-ups of issue 19: the same transitions (time, event, states, sender), utterances
and emotion changes as the reference recorded from the code before them.

The reference (`tests/data/reference/seeded_hour_seed0.json`) was written by
`python -m cyborg.bench.system_run tests/data/reference/seeded_hour_seed0.json`
at commit "reference trace before optimising". A change meant to alter what the
system does (a new default behaviour, other jokes) writes it again in the same
commit, saying so; an optimisation never does.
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


def test_seeded_hour_matches_reference() -> None:
    reference = json.loads(REFERENCE.read_text())
    ours = json.loads(json.dumps(seeded_trace(3600.0, seed=0)))  # tuples -> lists as stored
    assert set(ours) == set(reference)
    differences = [
        d for kind in reference if (d := first_difference(kind, ours[kind], reference[kind]))
    ]
    assert differences == []
    assert len(reference["transitions"]) > 200  # the hour was busy (223 since issue 28)
