"""The controller's guard against transitions that never let simulated time pass: after
exactly SPIN_LIMIT transitions more at one instant it pauses SPIN_PAUSE and says so."""

from __future__ import annotations

import itertools
import logging
from collections import Counter

import pytest

from cyborg.controller.node import SPIN_LIMIT, SPIN_PAUSE
from cyborg.middleware.embedded import EmbeddedSystem
from tests.controller.scripted import Script
from tests.controller.test_controller import Rig

CYCLE = {
    "ping": {"action": "ping/ping", "transitions": {"succeeded": "pong", "aborted": "ping"}},
    "pong": {"action": "pong/pong", "transitions": {"succeeded": "ping", "aborted": "ping"}},
}


@pytest.mark.timeout(60)
def test_each_instant_holds_exactly_the_spin_limit_and_the_pause_is_said(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    instant = Script("succeed", after=0.0)
    rig = Rig(system, CYCLE, ping=instant, pong=instant)
    caplog.set_level(logging.WARNING)
    rig.run(SPIN_PAUSE * 3.5)
    per_instant = Counter(t.stamp for t in rig.transitions)
    stamps = sorted(per_instant)
    assert len(stamps) == 4  # three pauses in 3.5 pauses' time, and the fourth instant
    # the first at an instant and SPIN_LIMIT more, then time passes (the last is cut short)
    assert [per_instant[s] for s in stamps[:-1]] == [SPIN_LIMIT + 1] * 3
    assert [b - a for a, b in itertools.pairwise(stamps)] == pytest.approx(
        [SPIN_PAUSE] * 3,
        abs=1e-6,  # stamps are epoch seconds: float resolution
    )
    said = [r.getMessage() for r in caplog.records if "without time passing" in r.getMessage()]
    assert per_instant[stamps[-1]] <= SPIN_LIMIT + 1
    assert len(said) == sum(1 for s in stamps if per_instant[s] == SPIN_LIMIT + 1)  # one a pause
    assert said[0] in {
        f"{SPIN_LIMIT} transitions without time passing (last: {state}): a flood of events, "
        f"or modules that finish at once in a cycle; pausing {SPIN_PAUSE * 1000:.0f} ms"
        for state in ("ping", "pong")
    }
