"""Soak: the whole embedded system for hours of simulated time with a random user.

Checked: no invariant violated at any transition (configuration, resources,
allowed transitions), every state left within its `max_duration` (plus its
preempt timeout), the transition log complete (the JSON-lines log holds every
transition of the controller once, in order), and the process's resident
memory grows by less than 10 % after warm-up.

Short form (CI): 1 simulated hour. Full form (24 simulated hours, a
few minutes of wall time): `scripts/test.sh --runslow tests/soak -k 24`.
"""

from __future__ import annotations

import gc
import time
from dataclasses import dataclass, field
from pathlib import Path

import psutil
import pytest

from tests.faults.watch import log_problems
from tests.faults.world import World
from tests.soak.log import JsonLog
from tests.soak.user import RandomUser

MAX_GROWTH = 0.10
CHUNK_S = 600.0
"""The recorder's in-memory lists are emptied after every chunk (the log is on disk)."""


@dataclass
class SoakResult:
    simulated_s: float
    wall_s: float = 0.0
    transitions: int = 0
    rss_warm_mb: float = 0.0
    rss_end_mb: float = 0.0
    actions: dict[str, int] = field(default_factory=dict)

    @property
    def growth(self) -> float:
        return (self.rss_end_mb - self.rss_warm_mb) / self.rss_warm_mb


def rss_mb() -> float:
    gc.collect()
    return float(psutil.Process().memory_info().rss) / 2**20


def soak(world: World, log: JsonLog, hours: float, seed: int, warm_up_s: float) -> SoakResult:
    user = RandomUser(world.launcher, seed)
    result = SoakResult(hours * 3600.0)
    start = time.perf_counter()
    elapsed = 0.0
    while elapsed < result.simulated_s:
        step = min(CHUNK_S, result.simulated_s - elapsed)
        user.run(step)
        elapsed += step
        log.flush_memory()
        if elapsed <= warm_up_s:
            result.rss_warm_mb = rss_mb()
    result.wall_s = time.perf_counter() - start
    result.rss_end_mb = rss_mb()
    result.transitions = world.watch.count
    result.actions = dict(user.done)
    return result


def run_and_check(home: Path, hours: float, seed: int, warm_up_s: float) -> SoakResult:
    world = World(home, seed=seed, keep_transitions=False)
    log = JsonLog(world.recorder, home / "soak-log.jsonl")
    try:
        result = soak(world, log, hours, seed, warm_up_s)
        print(result)
        assert world.watch.problems == []
        assert world.watch.check_now(world.controller) == []
        assert log_problems(world.watch, log.transitions()) == []
        assert result.transitions > hours * 20  # the system was busy
        assert result.growth < MAX_GROWTH, f"memory grew {result.growth:.1%} after warm-up"
        return result
    finally:
        log.close()
        world.close()


def test_soak_one_simulated_hour(tmp_path: Path) -> None:
    run_and_check(tmp_path, hours=1.0, seed=1, warm_up_s=1200.0)


@pytest.mark.slow
@pytest.mark.timeout(3600)
def test_soak_24_simulated_hours(tmp_path: Path) -> None:
    run_and_check(tmp_path, hours=24.0, seed=24, warm_up_s=3600.0)
