"""Fault: databases locked by another process, and damaged while the system runs.

Injected: (1) a second process holds `BEGIN EXCLUSIVE` on the navigation
database (WAL) while a user asks where a place is; (2) a second process holds
`BEGIN EXCLUSIVE` on the motivator database (rollback journal) while the
motivator decides; (3) both files are overwritten with random bytes.
Expected recovery: navigation readers are not blocked by a writer, so the
question is answered; the motivator logs, keeps deciding from memory and
writes its saturations once the lock is gone (nothing lost); a damaged file is
logged, never rewritten, and the modules and the controller keep running.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

from cyborg.motivator.store import MotivatorStore
from tests.faults.locker import DatabaseLocker
from tests.faults.world import World


def ask_where(world: World, place: str) -> bool:
    world.launcher.send_event("conversation_detected")
    assert world.wait_state("conversation", 2)
    heard = len(world.recorder.utterances)
    world.launcher.say(f"Where is the {place}?")
    return world.launcher.run_until(
        lambda: any(u.state == "navigation_talking" for u in world.recorder.utterances[heard:]),
        10,
    )


def test_a_locked_navigation_database_does_not_stop_answers(world: World) -> None:
    with DatabaseLocker(world.config.home / "navigation.db"):
        assert ask_where(world, "cafeteria")
    world.assert_healthy()


def saturations_on_disk(path: Path) -> dict[int, float]:
    with MotivatorStore(path) as store:
        return {e.id: e.saturation for e in store.events()}


def in_memory(motivator: Any) -> dict[int, float]:
    table = motivator.table
    return {int(i): float(s) for i, s in zip(table.ids, table.saturations, strict=True)}


def test_a_locked_motivator_database_loses_nothing(
    world: World, caplog: pytest.LogCaptureFixture
) -> None:
    motivator = world.module("motivator")
    path = world.config.home / "motivator.db"
    published = len(world.recorder.decisions)
    before = saturations_on_disk(path)
    with DatabaseLocker(path):
        explanation = motivator.decide()  # in idle: there is something to choose
        world.run(2.0)
    assert explanation["candidates_total"] > 0
    assert len(world.recorder.decisions) > published  # still deciding, still published
    assert any("locked by another program" in r.getMessage() for r in caplog.records)
    kept = in_memory(motivator)
    assert saturations_on_disk(path) == before != kept  # the lock kept the change in memory
    # the next decision with something to choose (back in idle) writes what was kept
    assert world.wait_state("idle", 400)
    motivator.decide()
    assert saturations_on_disk(path) == in_memory(motivator)
    world.assert_healthy()


def test_databases_damaged_while_running_are_logged_and_left_untouched(
    world: World, caplog: pytest.LogCaptureFixture
) -> None:
    home = world.config.home
    garbage: dict[str, bytes] = {}
    for name in ("motivator.db", "navigation.db"):
        path = home / name
        garbage[name] = os.urandom(path.stat().st_size)
        path.write_bytes(garbage[name])
    ask_where(world, "cafeteria")  # answered from a cached page or refused: never a crash
    assert world.wait_state("idle", 130)
    motivator = world.module("motivator")
    events_known = len(motivator.table.names)
    explanation = motivator.decide()
    assert explanation["candidates_total"] > 0  # decides from memory
    assert len(motivator.table.names) == events_known
    world.run(30.0)
    for name, data in garbage.items():
        assert (home / name).read_bytes() == data, f"{name} was rewritten"
    messages = [r.getMessage() for r in caplog.records]
    assert any("not a usable motivator database" in m for m in messages)
    assert world.wait_state("idle", 130)
    world.launcher.send_event("music_play")
    assert world.wait_state("music", 2)
    world.assert_healthy()
