"""Message field checks: what each ROS type accepts, normalises and refuses (the checks are
made once per type, so these hold for the fast paths as for the first message)."""

from __future__ import annotations

import numpy as np
import pytest

from cyborg.msgs.base import MessageError
from cyborg.msgs.cyborg_controller import EmotionalFeedback
from cyborg.msgs.geometry_msgs import Point, Pose, PoseWithCovariance
from cyborg.msgs.std_msgs import Header, String


def test_float64_takes_numbers_as_plain_floats() -> None:
    p = Point(1, np.float64(2.5), 3.0)
    assert (p.x, p.y, p.z) == (1.0, 2.5, 3.0)
    assert type(p.x) is float and type(p.y) is float
    for bad in (True, "1", None):
        with pytest.raises(MessageError, match=r"geometry_msgs/Point\.x: expected a number"):
            Point(bad, 0.0, 0.0)  # type: ignore[arg-type]


def test_fixed_arrays_become_tuples_of_floats_of_their_length() -> None:
    covariance = PoseWithCovariance(Pose(), [1] * 36).covariance  # type: ignore[arg-type]
    assert covariance == (1.0,) * 36 and all(type(v) is float for v in covariance)
    mixed = PoseWithCovariance(Pose(), (0.0,) * 35 + (np.float64(2.0),)).covariance
    assert type(mixed[-1]) is float
    with pytest.raises(MessageError, match="expected 36 items, got 35"):
        PoseWithCovariance(Pose(), (0.0,) * 35)
    with pytest.raises(MessageError, match="expected a number, got str"):
        PoseWithCovariance(Pose(), (0.0,) * 35 + ("x",))  # type: ignore[arg-type]
    with pytest.raises(MessageError, match="expected a sequence"):
        PoseWithCovariance(Pose(), "0" * 36)  # type: ignore[arg-type]


def test_float32_is_rounded_as_the_wire_would() -> None:
    feedback = EmotionalFeedback(0.1, 0.2, 0.3)
    assert feedback.delta_pleasure == float(np.float32(0.1))
    assert EmotionalFeedback(1e39, 0.0, 0.0).delta_pleasure == float("inf")


def test_strings_integers_and_nested_messages_are_checked() -> None:
    with pytest.raises(MessageError, match=r"std_msgs/String\.data: expected a string, got int"):
        String(3)  # type: ignore[arg-type]
    with pytest.raises(MessageError, match="out of range for uint32"):
        Header(-1, 0.0, "map")
    with pytest.raises(MessageError, match="expected an integer, got bool"):
        Header(True, 0.0, "map")
    with pytest.raises(MessageError, match="expected geometry_msgs/Point, got Header"):
        Pose(Header(), Pose().orientation)  # type: ignore[arg-type]
