"""Base classes of the message types and their field validation."""

from __future__ import annotations

import dataclasses
import math
import struct
from collections.abc import Callable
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
    return _checker(type_name)(value, where)


Checker = Callable[[Any, str], Any]
_CHECKERS: dict[str, Checker] = {}


def _checker(type_name: str) -> Checker:
    """The check of one ROS field type, made once: a message is checked on every
    construction (a 10 Hz pose is six of them), so the type is parsed only here."""
    check = _CHECKERS.get(type_name)
    if check is None:
        check = _CHECKERS[type_name] = _make_checker(type_name)
    return check


def _make_checker(type_name: str) -> Checker:
    if type_name.endswith("]"):
        return _array_checker(type_name)
    if type_name == "string":
        return _check_string
    if type_name in ("float64", "time", "duration"):
        return _check_float64
    if type_name == "float32":
        return _check_float32
    if type_name == "bool":
        return _check_bool
    if type_name in _INT_RANGES:
        low, high = _INT_RANGES[type_name]

        def check_int(value: Any, where: str) -> Any:
            if isinstance(value, bool) or not isinstance(value, int):
                raise MessageError(f"{where}: expected an integer, got {type(value).__name__}")
            if not low <= value <= high:
                raise MessageError(f"{where}: {value} is out of range for {type_name}")
            return value

        return check_int

    def check_message(value: Any, where: str) -> Any:
        # a nested message: its class checked itself when it was made
        expected = Message.registry.get(type_name)
        if expected is not None and not isinstance(value, expected):
            raise MessageError(f"{where}: expected {type_name}, got {type(value).__name__}")
        return value

    return check_message


def _array_checker(type_name: str) -> Checker:
    base, _, size = type_name[:-1].partition("[")
    item = _checker(base)
    floats = base in ("float64", "time", "duration")

    def check_array(value: Any, where: str) -> Any:
        if floats and type(value) is tuple and all(type(v) is float for v in value):
            items: tuple[Any, ...] = value  # already what the check would make
        else:
            if isinstance(value, str | bytes) or not hasattr(value, "__iter__"):
                raise MessageError(
                    f"{where}: expected a sequence for {type_name}, got {value!r:.60}"
                )
            items = tuple(item(v, where) for v in value)
        if size and len(items) != int(size):
            raise MessageError(f"{where}: expected {size} items, got {len(items)}")
        return items

    return check_array


def _check_string(value: Any, where: str) -> Any:
    if not isinstance(value, str):
        raise MessageError(f"{where}: expected a string, got {type(value).__name__}")
    return value


def _check_float64(value: Any, where: str) -> Any:
    if type(value) is float:
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise MessageError(f"{where}: expected a number, got {type(value).__name__}")
    return float(value)


def _check_float32(value: Any, where: str) -> Any:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise MessageError(f"{where}: expected a number, got {type(value).__name__}")
    return _to_float32(float(value))


def _check_bool(value: Any, where: str) -> Any:
    if not isinstance(value, bool):
        raise MessageError(f"{where}: expected a bool, got {type(value).__name__}")
    return value


class Message:
    """Base of every message type (subclasses are frozen dataclasses)."""

    _type: ClassVar[str] = ""
    _slot_types: ClassVar[tuple[str, ...]] = ()
    registry: ClassVar[dict[str, type[Message]]] = {}
    _checks: ClassVar[tuple[tuple[str, Checker, str], ...] | None] = None

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if cls._type:
            Message.registry[cls._type] = cls

    def __post_init__(self) -> None:
        cls = type(self)
        checks = cls.__dict__.get("_checks")
        if checks is None:
            checks = cls._compile_checks()
        for name, check, where in checks:
            value = getattr(self, name)
            checked = check(value, where)
            if checked is not value:
                object.__setattr__(self, name, checked)

    @classmethod
    def _compile_checks(cls) -> tuple[tuple[str, Checker, str], ...]:
        """(field, its check, its name in errors), made at the class's first message."""
        fields = dataclasses.fields(cls)  # type: ignore[arg-type]
        if len(fields) != len(cls._slot_types):  # pragma: no cover - a definition error
            raise TypeError(f"{cls._type}: {len(fields)} fields but {len(cls._slot_types)} types")
        checks = tuple(
            (f.name, _checker(type_name), f"{cls._type}.{f.name}")
            for f, type_name in zip(fields, cls._slot_types, strict=True)
        )
        cls._checks = checks
        return checks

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
