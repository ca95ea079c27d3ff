"""The collector is paused while a behaviour is built, and restored after, also on error."""

from __future__ import annotations

import gc

import pytest

from cyborg.behaviour.loader import load_behaviour_text
from cyborg.behaviour.problems import BehaviourError
from cyborg.gc_pause import paused_gc


def test_paused_then_restored_and_nesting_keeps_the_outer_pause() -> None:
    assert gc.isenabled()
    with paused_gc():
        assert not gc.isenabled()
        with paused_gc():
            assert not gc.isenabled()
        assert not gc.isenabled()  # the inner one does not re-enable early
    assert gc.isenabled()


def test_a_disabled_collector_stays_disabled() -> None:
    gc.disable()
    try:
        with paused_gc():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_a_failed_load_restores_the_collector() -> None:
    with pytest.raises(BehaviourError):
        load_behaviour_text("initial: nowhere\nstates: {}\n")
    assert gc.isenabled()
