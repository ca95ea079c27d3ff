"""Running a labelled conversation: the embedded demo, on simulated time, as `cyborg demo
--script` runs it, in a fresh data folder each time (so runs do not leak into each other and
a seed gives the same run). What it returns is what `--log` would have written, and the
transcript the demo would have printed, so a person can read what a visitor met.
"""

from __future__ import annotations

import io
import logging
import math
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cyborg.bench.conversation_judge import Judge, RouteLength, Verdict
from cyborg.bench.conversation_set import Conversation
from cyborg.cli.demo_command import SCRIPT_GAP, DemoSession
from cyborg.cli.demo_view import LiveView
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.models import Location

END_S = 2.0
"""Simulated seconds the run goes on after the script's last line (its last reply)."""


@dataclass
class Run:
    """One conversation run: its records (the `--log` lines), transcript and verdict."""

    conversation: Conversation
    records: list[dict[str, Any]]
    transcript: str
    verdict: Verdict


def route_lengths(map_path: Path) -> RouteLength:
    """Route length (m) between two points on the map the base drives on, None without one."""
    from cyborg.maps.planner import PlanningError, plan_route
    from cyborg.navigation.reach import RouteCheck

    grid = RouteCheck.from_map_file(map_path).grid
    cache: dict[tuple[tuple[float, float], tuple[float, float]], float | None] = {}

    def length(start: tuple[float, float], goal: tuple[float, float]) -> float | None:
        key = (start, goal)
        if key not in cache:
            try:
                cache[key] = plan_route(grid, start, goal).length_m
            except PlanningError:
                cache[key] = None
        return cache[key]

    return length


def records_of(
    conversation: Conversation, home: Path, seed: int = 0
) -> tuple[list[dict[str, Any]], str, list[Location]]:
    """Run the script in `home`: the records, the transcript and the places it ran with."""
    out = io.StringIO()
    view = LiveView(out, interactive_tty=False)
    records: list[dict[str, Any]] = []
    logger = logging.getLogger("cyborg")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        with EmbeddedLauncher(SystemConfig(home=home, seed=seed), speed=None) as launcher:
            session = DemoSession(launcher, view, out)
            launcher.recorder.listen(records.append)
            launcher.recorder.listen(view.on_record)
            session.feed(conversation.script)
            launcher.system.loop.run_until_complete(session.consume(SCRIPT_GAP))
            launcher.run_for(END_S)
            view.tick(launcher.recorder.elapsed() + 3600, "")
            view.close()
    finally:
        logger.setLevel(level)
    places = NavigationDatabase(home / "navigation.db").locations()
    return records, out.getvalue(), places


def run(
    conversation: Conversation,
    *,
    seed: int = 0,
    route_length: RouteLength | None = None,
    judge_with: Callable[[list[Location]], Judge] | None = None,
) -> Run:
    """Run and judge one conversation in a temporary data folder."""
    with tempfile.TemporaryDirectory(prefix="cyborg-conversation-") as folder:
        records, transcript, places = records_of(conversation, Path(folder), seed)
    judge = judge_with(places) if judge_with else Judge(places, route_length)
    return Run(conversation, records, transcript, judge.judge(conversation, records))


def percent(hits: int, total: int) -> float:
    """hits of total in per cent (nan for nothing to count: no figure is better than 0)."""
    return 100.0 * hits / total if total else math.nan
