"""Base classes of the message types and their field validation."""

from __future__ import annotations

import dataclasses
import math
import struct
from typing import Any, ClassVar

_INT_RANGES: dict[str, tuple[int, int]] = {
    "int8": (-(2**7), 2**7 - 1),
    "uint8": (0, 2**8 - 1),
    "int16": (-(2**15), 2**15 - 1),
    "uint16": (0, 2**16 - 1),
    "int32": (-(2**31), 2**31 - 1),
    "uint32": (0, 2**32 - 1),
    "int64": (-(2**63), 2**63 - 1),
    "uint64": (0, 2**64 - 1),
    "byte": (-(2**7), 2**7 - 1),
    "char": (0, 2**8 - 1),
}
_FLOAT32_MAX = 3.4028234663852886e38


class MessageError(TypeError):
    """A message field holds a value its ROS type cannot carry."""


def _to_float32(value: float) -> float:
    if math.isfinite(value) and abs(value) > _FLOAT32_MAX:
        return math.copysign(math.inf, value)
    return float(struct.unpack("<f", struct.pack("<f", value))[0])


def _coerce(type_name: str, value: Any, where: str) -> Any:
    """Check (and normalise) one value against a ROS field type."""
    if type_name.endswith("]"):
        base, _, size = type_name[:-1].partition("[")
        if isinstance(value, str | bytes) or not hasattr(value, "__iter__"):
            raise MessageError(f"{where}: expected a sequence for {type_name}, got {value!r:.60}")
        items = tuple(_coerce(base, item, where) for item in value)
        if size and len(items) != int(size):
            raise MessageError(f"{where}: expected {size} items, got {len(items)}")
        return items
    if type_name == "string":
        if not isinstance(value, str):
            raise MessageError(f"{where}: expected a string, got {type(value).__name__}")
        return value
    if type_name in ("float32", "float64", "time", "duration"):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise MessageError(f"{where}: expected a number, got {type(value).__name__}")
        return _to_float32(float(value)) if type_name == "float32" else float(value)
    if type_name == "bool":
        if not isinstance(value, bool):
            raise MessageError(f"{where}: expected a bool, got {type(value).__name__}")
        return value
    if type_name in _INT_RANGES:
        if isinstance(value, bool) or not isinstance(value, int):
            raise MessageError(f"{where}: expected an integer, got {type(value).__name__}")
        low, high = _INT_RANGES[type_name]
        if not low <= value <= high:
            raise MessageError(f"{where}: {value} is out of range for {type_name}")
        return value
    # a nested message: its class checks itself
    expected = Message.registry.get(type_name)
    if expected is not None and not isinstance(value, expected):
        raise MessageError(f"{where}: expected {type_name}, got {type(value).__name__}")
    return value


class Message:
    """Base of every message type (subclasses are frozen dataclasses)."""

    _type: ClassVar[str] = ""
    _slot_types: ClassVar[tuple[str, ...]] = ()
    registry: ClassVar[dict[str, type[Message]]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if cls._type:
            Message.registry[cls._type] = cls

    def __post_init__(self) -> None:
        fields = dataclasses.fields(self)  # type: ignore[arg-type]
        if len(fields) != len(self._slot_types):  # pragma: no cover - a definition error
            raise TypeError(f"{self._type}: {len(fields)} fields but {len(self._slot_types)} types")
        for field, type_name in zip(fields, self._slot_types, strict=True):
            value = getattr(self, field.name)
            checked = _coerce(type_name, value, f"{self._type}.{field.name}")
            if checked is not value:
                object.__setattr__(self, field.name, checked)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, Any]:
        """Plain data (nested messages as dicts), e.g. for JSON logs."""
        out: dict[str, Any] = {}
        for name in self.field_names():
            value = getattr(self, name)
            if isinstance(value, Message):
                value = value.to_dict()
            elif isinstance(value, tuple):
                value = [v.to_dict() if isinstance(v, Message) else v for v in value]
            out[name] = value
        return out


class ServiceSpec:
    """A service type: `_type` plus its Request and Response message classes."""

    _type: ClassVar[str] = ""
    Request: ClassVar[type[Message]]
    Response: ClassVar[type[Message]]


class ActionSpec:
    """An action type: `_type` plus its Goal, Result and Feedback message classes."""

    _type: ClassVar[str] = ""
    Goal: ClassVar[type[Message]]
    Result: ClassVar[type[Message]]
    Feedback: ClassVar[type[Message]]
