"""Shared fixtures: an embedded system on simulated time (shut down after each test) and a
fresh CYBORG_HOME."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.middleware.embedded import EmbeddedSystem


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
