"""Scenario WAY over ROS 2 (every module its own process, a private network namespace):
telling the way, a place by what it is for, the time, a correction (issue 28)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import Namespace, namespace
from tests.ros2.test_system import _scenario


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(600)
def test_scenario_way_passes_over_ros2(netns: Namespace) -> None:
    _scenario(netns, "WAY", 2.5)
