"""Changing the running behaviour on ROS 2 with `cyborg behaviour apply|undo --ros2`, with
every module its own process in a private network namespace (as tests/ros/test_live_change.py
on ROS 1)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import REPO, Namespace, cyborg_argv, namespace, python_argv

WAVER = REPO / "examples" / "node_api_module"


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


@pytest.mark.timeout(240)
def test_a_state_added_with_behaviour_apply_takes_the_next_event(netns: Namespace) -> None:
    netns.start(cyborg_argv("ros2", "node", "idle"), "idle.log")
    netns.start(cyborg_argv("ros2", "node", "conversation"), "conversation.log")
    netns.start(cyborg_argv("ros2", "node", f"cyborg_waver={WAVER / 'waver.py'}:start"),
                "waver.log")  # fmt: skip
    netns.start(cyborg_argv("ros2", "node", "controller"), "controller.log")
    run = netns.run(python_argv("checks.py", "live_change"), timeout=200)
    logs = netns.output("controller.log")[-3000:]
    assert run.returncode == 0, run.stderr[-3000:] + logs
    seen = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
    assert seen["BROKEN"] == "1 True"  # refused where it was run, with file:line
    assert seen["APPLY_RC"] == "0", seen.get("APPLY_OUT", "") + logs
    assert "+ state waving" in seen["APPLY_OUT"] and "active conversation" in seen["APPLY_OUT"]
    assert seen["KEPT"] == "True"  # the conversation's goal carried on through the change
    assert seen["ENTERED"] == "waver_wave conversation"
    assert seen["REFUSED"].startswith("1 ")
    assert "the active state waving is not in the new behaviour" in seen["REFUSED"]
    assert seen["UNDO"].startswith("0 ") and "- state waving" in seen["UNDO"], seen["UNDO"]
