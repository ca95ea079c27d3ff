"""The benchmark registry.

A benchmark is a function `fn(quick: bool) -> Iterable[Figure]` registered under
an area (`controller`, `planner`, ...). It measures and returns figures; it
asserts nothing. `quick=True` is the short form CI runs.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass

# One line per module that registers benchmarks.
BENCH_MODULES: tuple[str, ...] = (
    "cyborg.bench.controller_bench",
    "cyborg.bench.behaviour_change_bench",
    "cyborg.bench.base_bench",
    "cyborg.bench.emotion_bench",
    "cyborg.bench.behaviour_bench",
    "cyborg.bench.navigation_bench",
    "cyborg.bench.understanding_bench",
    "cyborg.bench.conversation_bench",
    "cyborg.bench.speech_bench",
    "cyborg.bench.demo_bench",
    "cyborg.bench.dashboard_bench",
    "cyborg.bench.replay_bench",
    "cyborg.bench.ros_bench",
    "cyborg.bench.ros_memory_bench",
    "cyborg.bench.ros2_bench",
    "cyborg.bench.ros2_up_bench",
    "cyborg.bench.system_bench",
)


@dataclass(frozen=True, slots=True)
class Figure:
    name: str
    """Dotted name, e.g. 'controller.event_to_active_p99_ms'."""
    value: float
    unit: str
    note: str = ""


BenchFn = Callable[[bool], Iterable[Figure]]
_REGISTRY: dict[str, list[tuple[str, BenchFn]]] = {}
_MIDDLEWARE: dict[str, str] = {}


def benchmark(area: str, middleware: str = "embedded") -> Callable[[BenchFn], BenchFn]:
    """Register a benchmark under `area`; `middleware` is what the systems it measures run
    over (`cyborg bench --ros2` runs the areas of ROS 2), the same for a whole area."""

    def register(fn: BenchFn) -> BenchFn:
        known = _MIDDLEWARE.setdefault(area, middleware)
        if known != middleware:
            raise ValueError(f"benchmark area {area} runs on {known}, not {middleware}")
        _REGISTRY.setdefault(area, []).append((fn.__name__, fn))
        return fn

    return register


def middleware_of(area: str) -> str:
    """The middleware the benchmarks of `area` run over."""
    return _MIDDLEWARE[area]


def load_all() -> dict[str, list[tuple[str, BenchFn]]]:
    for module_name in BENCH_MODULES:
        importlib.import_module(module_name)
    return _REGISTRY
