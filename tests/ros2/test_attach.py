"""`cyborg record` finds the system `cyborg ros2 up` runs by its run file: no `--ros2`, no
domain given, as the README prints the commands."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from tests.ros2.netns import Namespace, cyborg_argv, namespace


@pytest.fixture
def netns(tmp_path: Path) -> Iterator[Namespace]:
    yield from namespace(tmp_path)


def _until(predicate: object, what: str | Callable[[], str], timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():  # type: ignore[operator]
        assert time.monotonic() < deadline, what() if callable(what) else what
        time.sleep(0.2)


@pytest.mark.timeout(240)
def test_record_attaches_to_ros2_up_without_being_told(netns: Namespace, tmp_path: Path) -> None:
    netns.start(cyborg_argv("ros2", "up", "--modules", "idle,controller"), "up.log")
    _until(lambda: "nodes on ROS 2 domain 0" in netns.output("up.log"), "ros2 up", 150)
    log = tmp_path / "live.jsonl"
    netns.start(cyborg_argv("record", "--log", str(log)), "record.log")

    def states() -> list[dict[str, object]]:
        lines = log.read_text().splitlines() if log.exists() else []
        return [r for r in map(json.loads, lines) if r["kind"] == "state"]

    _until(lambda: states(), lambda: "no state record: " + netns.output("record.log")[-2000:], 60)
    assert "attaching to the ROS 2 system in domain 0 (from " in netns.output("record.log")
