"""Shared fixtures: an embedded system on simulated time (shut down after each test) and a
fresh CYBORG_HOME.

Optional system parts: a test that cannot run without one skips with a reason that
begins "needs <part>" (ROS 1, ROS 2, graphviz, espeak-ng, Chromium, audio). When
`CI=true` such a skip is reported as a failure instead, at collection (a module-level
skip) or at run time (a marker or `pytest.skip`): CI installs every part, so a
missing one there is a broken setup, not a reason to pass quietly.
"""

from __future__ import annotations

import os
import re
from collections.abc import Generator, Iterator
from pathlib import Path

import pytest
from _pytest.reports import CollectReport, TestReport
from pluggy import Result

from cyborg.middleware.embedded import EmbeddedSystem

pytest_plugins = ["pytester"]


@pytest.fixture
def system() -> Iterator[EmbeddedSystem]:
    sim = EmbeddedSystem(seed=1)
    yield sim
    sim.shutdown()


@pytest.fixture
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A fresh CYBORG_HOME: the project's databases and files for this test only."""
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path))
    return tmp_path


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--runslow", action="store_true", help="run the long soak/benchmark forms")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="long form: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


# the reason of a skip for a missing optional system part
MISSING_PART = re.compile(r"^(Skipped: )?needs (ROS 1|ROS 2|graphviz|espeak-ng|Chromium|audio)\b")


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() == "true"


def _skip_reason(report: CollectReport | TestReport) -> str | None:
    if not report.skipped or hasattr(report, "wasxfail"):
        return None
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2])
    return None


def _fail_missing_part(report: CollectReport | TestReport) -> None:
    reason = _skip_reason(report)
    if reason is None or not in_ci() or not MISSING_PART.match(reason):
        return
    report.outcome = "failed"
    reason = reason.removeprefix("Skipped: ")
    report.longrepr = f"CI=true, so a missing optional part fails: {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(
    collector: pytest.Collector,
) -> Generator[None, Result[CollectReport], None]:
    outcome = yield
    _fail_missing_part(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(
    item: pytest.Item, call: pytest.CallInfo[None]
) -> Generator[None, Result[TestReport], None]:
    outcome = yield
    _fail_missing_part(outcome.get_result())
