"""Scenario WAY over ROS 1 (every module its own process): telling the way, a place by
what it is for, the time, a correction mid-sentence (issue 28)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.ros.test_system import _scenario_over_ros

pytestmark = pytest.mark.ros


@pytest.mark.slow  # minutes of multi-process wall time: CI's long step
@pytest.mark.timeout(450)
def test_scenario_way_passes_over_ros(ros_tmp: Path, tmp_path: Path) -> None:
    _scenario_over_ros("WAY", ros_tmp, tmp_path, 2.5)
