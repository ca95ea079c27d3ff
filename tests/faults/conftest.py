from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.faults.world import World

QUIET_MOTIVATOR = {"motivator": {"period": 100_000.0}}
"""The motivator decides once a day: the test alone drives the states."""


@pytest.fixture
def world(tmp_path: Path) -> Iterator[World]:
    w = World(tmp_path, options=QUIET_MOTIVATOR)
    yield w
    w.close()


@pytest.fixture
def live_world(tmp_path: Path) -> Iterator[World]:
    """The whole system with the motivator deciding as configured by default."""
    w = World(tmp_path)
    yield w
    w.close()
