"""Running a scenario on the embedded system and judging it."""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.checks import CheckResult, Step, contains_sequence, run_checks
from cyborg.scenarios.definitions import SCENARIOS, Scenario
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from cyborg.scenarios.handle import ScenarioHandle

Recorded = Callable[[dict[str, Any]], None]
"""A listener for every record of a run (what `--log` writes)."""


@dataclass
class ScenarioResult:
    name: str
    title: str
    passed: bool
    expected: list[Step]
    found: int
    checks: list[CheckResult]
    sim_seconds: float
    wall_seconds: float
    seed: int
    trace: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        data = asdict(self)
        data["expected"] = [list(s) for s in self.expected]
        return data


def scenario(name: str) -> Scenario:
    key = name.strip().upper()
    if key not in SCENARIOS:
        raise CyborgError(f"unknown scenario {name!r}: choose one of {', '.join(SCENARIOS)}")
    return SCENARIOS[key]


def prepare_home(home: Path, spec: Scenario) -> None:
    """The scenario's places and calendar in a fresh navigation database."""
    if not spec.calendar and not spec.places:
        return
    from cyborg.navigation.database import NavigationDatabase

    with NavigationDatabase(home / "navigation.db") as db:
        for name, x, y in spec.places:
            db.add_location(name, x, y)
        for place, start, end in spec.calendar:
            db.add_event(place, start, end, "weekdays")


def judge(spec: Scenario, handle: ScenarioHandle) -> tuple[bool, int, list[CheckResult]]:
    ok, found = contains_sequence(handle.transitions, spec.expected)
    checks = run_checks(handle, spec.checks)
    return ok and all(c.passed for c in checks), found, checks


UNTRACED = frozenset(
    {"pose", "decision", "pad", "spoken", "goal", "path_state", "emotions_enabled"}
)
"""Record kinds a scenario's trace leaves out (the --log file has them all)."""


def keep_for_trace(trace: list[dict[str, Any]]) -> Any:
    """A recorder listener keeping what a trace shows (not poses or decisions)."""
    return lambda r: trace.append(r) if r["kind"] not in UNTRACED else None


def play(
    spec: Scenario, handle: ScenarioHandle, seed: int, started: float, trace: list[dict[str, Any]]
) -> ScenarioResult:
    """Run the scenario's script on a started system and judge what was observed."""
    begin = handle.now()
    handle.run_for(0.1)
    spec.script(handle)
    handle.run_for(1.0)
    passed, found, checks = judge(spec, handle)
    return ScenarioResult(
        spec.name,
        spec.title,
        passed,
        spec.expected,
        found,
        checks,
        round(handle.now() - begin, 1),
        round(time.perf_counter() - started, 2),
        seed,
        trace,
    )


def run_scenario(name: str, seed: int = 0, record: Recorded | None = None) -> ScenarioResult:
    """Scenario `name` on the embedded system; `record` gets every record (a --log file)."""
    spec = scenario(name)
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="cyborg-scenario-") as tmp:
        home = Path(tmp)
        prepare_home(home, spec)
        trace: list[dict[str, Any]] = []
        with EmbeddedLauncher(SystemConfig(home=home, seed=seed), start=spec.start) as launcher:
            launcher.recorder.listen(keep_for_trace(trace))
            if record is not None:
                launcher.recorder.listen(record)
            return play(spec, EmbeddedHandle(launcher), seed, started, trace)
