"""nav_msgs types: the map as map_server publishes it on `/map`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from cyborg.msgs.base import Message
from cyborg.msgs.geometry_msgs import Pose
from cyborg.msgs.std_msgs import Header

FREE = 0
OCCUPIED = 100
UNKNOWN = -1
"""Cell values of an OccupancyGrid (occupancy in percent; -1 unknown)."""


@dataclass(frozen=True, slots=True)
class MapMetaData(Message):
    _type: ClassVar[str] = "nav_msgs/MapMetaData"
    _slot_types: ClassVar[tuple[str, ...]] = (
        "time",
        "float32",
        "uint32",
        "uint32",
        "geometry_msgs/Pose",
    )
    map_load_time: float = 0.0
    resolution: float = 0.0
    """metres per cell"""
    width: int = 0
    height: int = 0
    origin: Pose = field(default_factory=Pose)
    """the pose of cell (0, 0)'s corner in the map frame"""


@dataclass(frozen=True, slots=True)
class OccupancyGrid(Message):
    _type: ClassVar[str] = "nav_msgs/OccupancyGrid"
    _slot_types: ClassVar[tuple[str, ...]] = ("std_msgs/Header", "nav_msgs/MapMetaData", "int8[]")
    header: Header = field(default_factory=Header)
    info: MapMetaData = field(default_factory=MapMetaData)
    data: tuple[int, ...] = ()
    """row-major, row 0 at the origin (min y), values FREE..OCCUPIED or UNKNOWN"""
