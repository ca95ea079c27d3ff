"""std_msgs and std_srvs types the system uses."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from cyborg.msgs.base import Message, ServiceSpec


@dataclass(frozen=True, slots=True)
class String(Message):
    _type: ClassVar[str] = "std_msgs/String"
    _slot_types: ClassVar[tuple[str, ...]] = ("string",)
    data: str = ""


@dataclass(frozen=True, slots=True)
class Bool(Message):
    _type: ClassVar[str] = "std_msgs/Bool"
    _slot_types: ClassVar[tuple[str, ...]] = ("bool",)
    data: bool = False


@dataclass(frozen=True, slots=True)
class Float64(Message):
    _type: ClassVar[str] = "std_msgs/Float64"
    _slot_types: ClassVar[tuple[str, ...]] = ("float64",)
    data: float = 0.0


@dataclass(frozen=True, slots=True)
class Header(Message):
    _type: ClassVar[str] = "std_msgs/Header"
    _slot_types: ClassVar[tuple[str, ...]] = ("uint32", "time", "string")
    seq: int = 0
    stamp: float = 0.0
    frame_id: str = ""


@dataclass(frozen=True, slots=True)
class EmptyRequest(Message):
    _type: ClassVar[str] = "std_srvs/EmptyRequest"


@dataclass(frozen=True, slots=True)
class EmptyResponse(Message):
    _type: ClassVar[str] = "std_srvs/EmptyResponse"


class Empty(ServiceSpec):
    """std_srvs/Empty."""

    _type = "std_srvs/Empty"
    Request = EmptyRequest
    Response = EmptyResponse
