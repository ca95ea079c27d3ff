"""The motivator's grouped database writes: straight through at a robot's pace, grouped
when a simulation decides faster, nothing lost at shutdown or to a locked file."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.store import MotivatorStore, MotivatorStoreError
from cyborg.motivator.writes import GroupedWrites
from tests.motivator.test_motivator_node import start


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def decision(i: int) -> dict[str, object]:
    return {"stamp": float(i), "state": "idle", "chosen": None, "reason": f"r{i}"}


@pytest.fixture
def store(tmp_path: Path):
    with MotivatorStore(tmp_path / "m.db") as s:
        yield s


def test_a_robots_pace_writes_each_decision_at_once(store: MotivatorStore) -> None:
    clock = FakeClock()
    writes = GroupedWrites(store, rate=10.0, burst=2, clock=clock)
    for i in range(20):
        clock.now += 0.2  # five a second, under the rate
        writes.add([], decision(i))
        assert writes.held == 0
        assert store.decisions(1) == [decision(i)]
    assert writes.commits == 20


def test_faster_writes_are_grouped_and_committed_together(store: MotivatorStore) -> None:
    clock = FakeClock()
    writes = GroupedWrites(store, rate=10.0, burst=2, clock=clock)
    event = store.events("idle")[0]
    for i in range(50):
        clock.now += 0.001  # a thousand a second
        writes.add([(event.id, i / 100)], decision(i))
    assert writes.commits == 2  # the burst, then held
    assert writes.held == 48
    assert store.decisions(1) == [decision(1)]
    clock.now += 0.1
    writes.add([], decision(50))
    assert writes.held == 0 and writes.commits == 3
    assert store.decisions(100) == [decision(i) for i in range(51)]
    assert store.events("idle")[0].saturation == pytest.approx(0.49)


def test_a_locked_file_keeps_what_was_held_for_the_next_write(tmp_path: Path) -> None:
    with MotivatorStore(tmp_path / "m.db", timeout=0.01) as store:
        event = store.events("idle")[0]
        writes = GroupedWrites(store, rate=10.0, burst=1, keep=4, clock=FakeClock())
        holder = sqlite3.connect(store.path)
        holder.execute("BEGIN EXCLUSIVE")
        with pytest.raises(MotivatorStoreError, match="locked"):
            writes.add([(event.id, 0.3)], decision(0))
        for i in range(1, 4):
            writes.add([], decision(i))  # no token left: held
        holder.rollback()
        holder.close()
        writes.flush()
        assert store.decisions(10) == [decision(i) for i in range(4)]
        assert store.events("idle")[0].saturation == pytest.approx(0.3)
        writes.add([], decision(4))
        writes.flush()
        assert store.decisions(10) == [decision(i) for i in range(1, 5)]  # the last `keep`


def test_held_writes_are_committed_when_the_node_shuts_down(tmp_path: Path) -> None:
    with MotivatorStore(tmp_path / "m.db") as store:
        system = EmbeddedSystem(seed=3)
        controller, _, motivator = start(system, store, period=0.5)
        controller.enter("idle")
        system.run_for(600.0)  # 1,200 decisions in well under a wall second
        assert motivator._writes.held > 0
        system.shutdown()
        assert motivator._writes.held == 0
        assert store.decisions(50) == controller.decisions[-50:]
