"""geometry_msgs types: poses in the map frame."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from cyborg.msgs.base import Message
from cyborg.msgs.std_msgs import Header


@dataclass(frozen=True, slots=True)
class Point(Message):
    _type: ClassVar[str] = "geometry_msgs/Point"
    _slot_types: ClassVar[tuple[str, ...]] = ("float64", "float64", "float64")
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0


@dataclass(frozen=True, slots=True)
class Quaternion(Message):
    _type: ClassVar[str] = "geometry_msgs/Quaternion"
    _slot_types: ClassVar[tuple[str, ...]] = ("float64", "float64", "float64", "float64")
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    w: float = 1.0

    @classmethod
    def from_yaw(cls, yaw: float) -> Quaternion:
        """A rotation of `yaw` radians about z."""
        return cls(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))

    def yaw(self) -> float:
        """The rotation about z, in radians."""
        return math.atan2(
            2.0 * (self.w * self.z + self.x * self.y), 1.0 - 2.0 * (self.y**2 + self.z**2)
        )


@dataclass(frozen=True, slots=True)
class Pose(Message):
    _type: ClassVar[str] = "geometry_msgs/Pose"
    _slot_types: ClassVar[tuple[str, ...]] = ("geometry_msgs/Point", "geometry_msgs/Quaternion")
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)

    @classmethod
    def from_xy_yaw(cls, x: float, y: float, yaw: float = 0.0) -> Pose:
        return cls(Point(x, y, 0.0), Quaternion.from_yaw(yaw))


@dataclass(frozen=True, slots=True)
class PoseStamped(Message):
    _type: ClassVar[str] = "geometry_msgs/PoseStamped"
    _slot_types: ClassVar[tuple[str, ...]] = ("std_msgs/Header", "geometry_msgs/Pose")
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


def _zero_covariance() -> tuple[float, ...]:
    return (0.0,) * 36


@dataclass(frozen=True, slots=True)
class PoseWithCovariance(Message):
    _type: ClassVar[str] = "geometry_msgs/PoseWithCovariance"
    _slot_types: ClassVar[tuple[str, ...]] = ("geometry_msgs/Pose", "float64[36]")
    pose: Pose = field(default_factory=Pose)
    covariance: tuple[float, ...] = field(default_factory=_zero_covariance)


@dataclass(frozen=True, slots=True)
class PoseWithCovarianceStamped(Message):
    _type: ClassVar[str] = "geometry_msgs/PoseWithCovarianceStamped"
    _slot_types: ClassVar[tuple[str, ...]] = (
        "std_msgs/Header",
        "geometry_msgs/PoseWithCovariance",
    )
    header: Header = field(default_factory=Header)
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
