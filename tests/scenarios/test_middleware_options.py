"""`cyborg scenario`'s middleware options: mistakes are one line, before anything starts."""

from __future__ import annotations

import pytest

from tests.cli import run_cli


def test_ros_and_ros2_together_is_one_clear_line(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "scenario", "A", "--ros", "--ros2")
    assert code != 0
    assert (
        err.strip() == "cyborg: error: --ros and --ros2 exclude each other: choose one middleware"
    )


def test_speed_without_a_process_middleware_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "scenario", "A", "--speed", "5")
    assert code != 0
    assert err.strip() == (
        "cyborg: error: --speed is for --ros/--ros2 (the embedded run paces itself)"
    )


@pytest.mark.parametrize("middleware", [[], ["--ros"]])
def test_compose_without_ros2_is_refused(
    capsys: pytest.CaptureFixture[str], middleware: list[str]
) -> None:
    code, _, err = run_cli(capsys, "scenario", "A", *middleware, "--compose")
    assert code != 0
    assert err.strip() == (
        "cyborg: error: --compose is for --ros2 (rospy runs one node per process)"
    )
