"""Names of the robot's original controller that cyborg answers to over ROS."""

from __future__ import annotations

import sys
from typing import Any

import pytest

from cyborg.msgs.std_msgs import Bool, String

pytestmark = pytest.mark.ros


def cyborg(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]


def test_the_original_emotional_controler_topic_switches_the_emotion_system(
    ros: Any, peers: Any
) -> None:
    node = ros.node
    status: list[bool] = []
    sub = node.subscribe(
        "/cyborg_controller/emotional_controller_status", Bool, lambda m, i: status.append(m.data)
    )
    switch = node.publisher("/cyborg_controller/emotional_controler", String)  # sic
    try:
        emotion = peers.command(cyborg("ros", "node", "emotion"))
        assert ros.run_until(lambda: status == [True], 30.0), emotion.output()
        assert ros.run_until(lambda: switch.subscriber_count() > 0, 10.0)
        switch.publish(String("off"))
        assert ros.run_until(lambda: status[-1:] == [False], 10.0), status
        switch.publish(String("on"))
        assert ros.run_until(lambda: status[-1:] == [True], 10.0), status
    finally:
        sub.close()
        switch.close()
