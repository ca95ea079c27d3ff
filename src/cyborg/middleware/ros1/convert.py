"""Conversion between the project's message dataclasses and genpy classes, field by field.

Both sides name their fields as the `.msg` files do, so the conversion walks
`_slot_types`: primitives pass through, `time`/`duration` become genpy
`Time`/`Duration` (floats of seconds on our side), arrays become lists (tuples
on our side) and nested messages convert recursively. genpy classes are found
by type name (`pkg/Name` -> `pkg.msg.Name`, or `pkg.srv.Name` for service parts);
`cyborg_controller`'s are the robot's own package where one is importable, else the
generated ones cyborg carries (`build.generated`).
"""

from __future__ import annotations

import functools
import importlib
from typing import Any, TypeVar

from cyborg.middleware.ros1.build.generated import use_generated_classes
from cyborg.msgs.base import ActionSpec, Message, MessageError, ServiceSpec

M_ = TypeVar("M_", bound=Message)

_PRIMITIVES = frozenset(
    {
        "bool", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
        "float32", "float64", "string", "byte", "char",
    }
)  # fmt: skip


use_generated_classes()


@functools.cache
def ros_class(type_name: str) -> Any:
    """The genpy class of `pkg/Name` (a message or a service part), imported on demand."""
    package, _, name = type_name.partition("/")
    if not package or not name:
        raise MessageError(f"not a ROS type name: {type_name!r}")
    for kind in ("msg", "srv"):
        try:
            module = importlib.import_module(f"{package}.{kind}")
        except ImportError:
            continue
        cls = getattr(module, name, None)
        if cls is not None:
            return cls
    raise MessageError(f"no Python class for ROS type {type_name} (is its package installed?)")


def ros_service_class(srv_type: type[ServiceSpec]) -> Any:
    return _service_class(srv_type._type)


@functools.cache
def _service_class(type_name: str) -> Any:
    package, _, name = type_name.partition("/")
    try:
        return getattr(importlib.import_module(f"{package}.srv"), name)
    except (ImportError, AttributeError) as exc:
        raise MessageError(f"no Python class for ROS service {type_name}") from exc


def ros_action_classes(action_type: type[ActionSpec]) -> tuple[Any, Any, Any]:
    """(ActionGoal, ActionResult, ActionFeedback) genpy classes of an action."""
    return _action_classes(action_type._type)


@functools.cache
def _action_classes(type_name: str) -> tuple[Any, Any, Any]:
    package, _, name = type_name.partition("/")
    try:
        module = importlib.import_module(f"{package}.msg")
        return (
            getattr(module, f"{name}Goal"),
            getattr(module, f"{name}Result"),
            getattr(module, f"{name}Feedback"),
        )
    except (ImportError, AttributeError) as exc:
        raise MessageError(f"no Python classes for ROS action {type_name}") from exc


def _check_fields(msg_type: type[Message], cls: Any) -> None:
    ours, theirs = msg_type.field_names(), tuple(cls.__slots__)
    if ours != theirs:
        raise MessageError(f"{msg_type._type}: fields {ours} do not match ROS's {theirs}")


def to_ros(msg: Message) -> Any:
    """The genpy instance equal to `msg`."""
    cls = ros_class(msg._type)
    _check_fields(type(msg), cls)
    values = [
        _value_to_ros(t, getattr(msg, name))
        for name, t in zip(msg.field_names(), msg._slot_types, strict=True)
    ]
    return cls(*values)


def _value_to_ros(type_name: str, value: Any) -> Any:
    if type_name.endswith("]"):
        base = type_name[: type_name.index("[")]
        if base in ("uint8", "char"):
            return bytes(value)
        return [_value_to_ros(base, v) for v in value]
    if type_name in _PRIMITIVES:
        return value
    if type_name in ("time", "duration"):
        import genpy

        return (genpy.Time if type_name == "time" else genpy.Duration).from_sec(value)
    return to_ros(value)


def from_ros(ros_msg: Any, msg_type: type[M_]) -> M_:
    """Our dataclass equal to genpy instance `ros_msg`; MessageError when it cannot be."""
    _check_fields(msg_type, type(ros_msg))
    values = [
        _value_from_ros(t, getattr(ros_msg, name))
        for name, t in zip(msg_type.field_names(), msg_type._slot_types, strict=True)
    ]
    return msg_type(*values)


def _value_from_ros(type_name: str, value: Any) -> Any:
    if type_name.endswith("]"):
        base = type_name[: type_name.index("[")]
        if isinstance(value, bytes | bytearray):
            return tuple(value)
        return tuple(_value_from_ros(base, v) for v in value)
    if type_name in _PRIMITIVES:
        if type_name == "string" and isinstance(value, bytes):
            return value.decode("utf-8", "replace")
        return value
    if type_name in ("time", "duration"):
        return float(value.to_sec())
    nested = Message.registry.get(type_name)
    if nested is None:
        raise MessageError(f"no message class for nested type {type_name}")
    return from_ros(value, nested)
