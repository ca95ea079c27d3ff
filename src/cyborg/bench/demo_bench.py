"""Benchmarks of the proof-of-concept system (they measure, never assert)."""

from __future__ import annotations

import logging
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.runner import run_scenario


@benchmark("demo")
def system_bench(quick: bool) -> list[Figure]:
    """Start-up time of the whole embedded system and its simulated-time speed."""
    logging.getLogger("cyborg").setLevel(logging.ERROR)
    sim = 60.0 if quick else 600.0
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        with EmbeddedLauncher(SystemConfig(home=Path(folder))) as launcher:
            launcher.run_until(lambda: launcher.recorder.state == "idle", 10)
            ready = time.perf_counter() - started
            begin = time.perf_counter()
            launcher.run_for(sim)
            wall = time.perf_counter() - begin
    return [
        Figure("demo.startup_to_idle_ms", round(ready * 1000, 1), "ms"),
        Figure("demo.simulated_per_wall_second", round(sim / wall, 1), "x", f"{sim:g} s run"),
    ]


@benchmark("demo")
def scenario_bench(quick: bool) -> list[Figure]:
    """Wall time of each thesis scenario (the CI bar is 30 s each)."""
    logging.getLogger("cyborg").setLevel(logging.ERROR)
    names = ("D",) if quick else ("A", "B", "C", "D")
    figures = []
    for name in names:
        result = run_scenario(name)
        figures.append(
            Figure(
                f"demo.scenario_{name}_wall_s",
                result.wall_seconds,
                "s",
                f"{result.sim_seconds:g} s simulated, {'passed' if result.passed else 'FAILED'}",
            )
        )
    return figures
