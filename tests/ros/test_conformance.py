"""The node API's promises (tests/conformance/promises.py) on ROS 1, against the suite's
rosmaster, with this process as the node."""

from __future__ import annotations

from typing import Any

import pytest

from tests.conformance.promises import PROMISES, expected

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("name", [expected("ros1", name) for name in PROMISES])
def test_ros1_keeps_the_promise(ros: Any, name: str) -> None:
    PROMISES[name](ros, ros.node)
