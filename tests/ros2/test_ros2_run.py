"""`cyborg ros2 run FILE ARGS`: a plain rclpy file runs in the ROS 2 env, its ROS arguments
passed on, one short command instead of finding that env's interpreter by hand."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import Namespace, cyborg_argv, namespace

MODULE = """
import sys
import rclpy
from rclpy.node import Node
import cyborg_controller.action  # the interfaces `cyborg ros2 setup` built

rclpy.init(args=sys.argv)
node = Node("run_probe")
node.declare_parameter("duration", 1.0)
print("DURATION", node.get_parameter("duration").value, flush=True)
node.destroy_node()
rclpy.shutdown()
sys.exit(3)
"""


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


@pytest.mark.timeout(120)
def test_a_plain_rclpy_file_runs_with_its_ros_arguments(netns: Namespace, tmp_path: Path) -> None:
    script = tmp_path / "probe.py"
    script.write_text(MODULE)
    env = dict(netns.env)
    env.pop("CYBORG_ROS2_PYTHON")  # as a user runs it: the env `cyborg ros2 setup` made
    env["PYTHONPATH"] = "/nowhere"  # e.g. left by `cyborg ros env`: must not reach rclpy
    run = netns.run(
        cyborg_argv("ros2", "run", str(script), "--ros-args", "-p", "duration:=2.5"),
        timeout=100,
        env=env,
    )
    assert "DURATION 2.5" in run.stdout, run.stderr[-2000:]
    assert run.returncode == 3  # the file's own exit code: it replaced the command


def test_a_missing_file_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    from tests.cli import run_cli

    code, _, err = run_cli(capsys, "ros2", "run", "no/such/greeter.py", "--ros-args")
    assert code != 0 and "no Python file at 'no/such/greeter.py'" in err
