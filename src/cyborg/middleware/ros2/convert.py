"""Conversion between the project's message dataclasses and rclpy's message classes.

Our types carry ROS 1 names (`cyborg_controller/SystemState`); the ROS 2 class
is found by the ROS 2 layout: `pkg.msg.Name`, a service part `pkg/NameRequest`
is `pkg.srv.Name.Request`, an action part `pkg/NameGoal` is
`pkg.action.Name.Goal`, and an action `pkg/NameAction` is `pkg.action.Name`.
Fields are converted by name, as ROS 1's `convert.py` does: primitives pass
through, `time`/`duration` become `builtin_interfaces` Time/Duration (floats of
seconds on our side), arrays become lists/bytes (tuples on our side), nested
messages convert recursively.

Two deliberate differences from ROS 1 (see docs/ros2.md):
- `std_msgs/Header` has no `seq` on ROS 2: it is dropped on the way out and 0
  on the way in.
- The simulated base's `move_base_msgs/MoveBaseAction` is Nav2's
  `nav2_msgs/action/NavigateToPose` on ROS 2, so a real Nav2 stack can take the
  simulated base's place: `target_pose` is the goal's `pose`, `base_position`
  the feedback's `current_pose`; Nav2's other fields keep their defaults.
"""

from __future__ import annotations

import functools
import importlib
from typing import Any, TypeVar

from cyborg.msgs.base import ActionSpec, Message, MessageError, ServiceSpec

M_ = TypeVar("M_", bound=Message)

_PRIMITIVES = frozenset(
    {
        "bool", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
        "float32", "float64", "string", "byte", "char",
    }
)  # fmt: skip
_INTEGERS = frozenset(
    {"int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "byte", "char"}
)

ACTION_NAMES: dict[str, str] = {
    "move_base_msgs/MoveBaseAction": "nav2_msgs/NavigateToPose",
}
"""Our action type -> the ROS 2 action (package/Name) it is on the wire."""
PART_NAMES: dict[str, str] = {
    "move_base_msgs/MoveBaseGoal": "nav2_msgs/NavigateToPoseGoal",
    "move_base_msgs/MoveBaseResult": "nav2_msgs/NavigateToPoseResult",
    "move_base_msgs/MoveBaseFeedback": "nav2_msgs/NavigateToPoseFeedback",
}
FIELD_NAMES: dict[str, dict[str, str]] = {
    "move_base_msgs/MoveBaseGoal": {"target_pose": "pose"},
    "move_base_msgs/MoveBaseFeedback": {"base_position": "current_pose"},
}
"""Our field -> the ROS 2 field, per our type (where the names differ)."""
ROS1_ONLY: dict[str, frozenset[str]] = {"std_msgs/Header": frozenset({"seq"})}
"""Fields ROS 2 does not have: dropped going out, defaults coming in."""


def _import(module: str, name: str) -> Any:
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError):
        return None


@functools.cache
def ros2_class(type_name: str) -> Any:
    """The rclpy class of our type `pkg/Name` (a message, a service or an action part)."""
    type_name = PART_NAMES.get(type_name, type_name)
    package, _, name = type_name.partition("/")
    if not package or not name:
        raise MessageError(f"not a ROS type name: {type_name!r}")
    cls = _import(f"{package}.msg", name)
    if cls is not None:
        return cls
    for suffix in ("Request", "Response"):
        if name.endswith(suffix):
            service = _import(f"{package}.srv", name[: -len(suffix)])
            if service is not None:
                return getattr(service, suffix)
    for suffix in ("Goal", "Result", "Feedback"):
        if name.endswith(suffix):
            action = _import(f"{package}.action", name[: -len(suffix)])
            if action is not None:
                return getattr(action, suffix)
    raise MessageError(
        f"no ROS 2 class for {type_name} (is its interface package built? `cyborg ros2 setup`)"
    )


@functools.cache
def ros2_service_class(type_name: str) -> Any:
    package, _, name = type_name.partition("/")
    cls = _import(f"{package}.srv", name)
    if cls is None:
        raise MessageError(f"no ROS 2 service {package}/srv/{name} (`cyborg ros2 setup`)")
    return cls


def service_class(srv_type: type[ServiceSpec]) -> Any:
    return ros2_service_class(srv_type._type)


@functools.cache
def ros2_action_class(type_name: str) -> Any:
    type_name = ACTION_NAMES.get(type_name, type_name)
    package, _, name = type_name.partition("/")
    if name.endswith("Action"):
        name = name[: -len("Action")]
    cls = _import(f"{package}.action", name)
    if cls is None:
        raise MessageError(f"no ROS 2 action {package}/action/{name} (`cyborg ros2 setup`)")
    return cls


def action_class(action_type: type[ActionSpec]) -> Any:
    return ros2_action_class(action_type._type)


def ros2_type_name(cls: Any) -> str:
    """`pkg/msg/Name` of an rclpy class (its module is pkg.msg._name)."""
    module = cls.__module__.split(".")
    return f"{module[0]}/{module[1]}/{cls.__name__}"


def _fields(msg_type: type[Message], cls: Any) -> list[tuple[str, str, str | None]]:
    """(our field, our slot type, their field or None when dropped)."""
    theirs = cls.get_fields_and_field_types()
    renames = FIELD_NAMES.get(msg_type._type, {})
    dropped = ROS1_ONLY.get(msg_type._type, frozenset())
    out: list[tuple[str, str, str | None]] = []
    for name, slot in zip(msg_type.field_names(), msg_type._slot_types, strict=True):
        their = renames.get(name, name)
        if name in dropped:
            out.append((name, slot, None))
        elif their not in theirs:
            raise MessageError(f"{msg_type._type}: field {name!r} is not in ROS 2's {cls.__name__}")
        else:
            out.append((name, slot, their))
    return out


def to_ros2(msg: Message) -> Any:
    """The rclpy instance equal to `msg`."""
    cls = ros2_class(msg._type)
    out = cls()
    for name, slot, their in _fields(type(msg), cls):
        if their is not None:
            setattr(out, their, _value_to_ros2(slot, getattr(msg, name)))
    return out


def _value_to_ros2(type_name: str, value: Any) -> Any:
    if type_name.endswith("]"):
        base = type_name[: type_name.index("[")]
        if base in ("uint8", "char"):
            return bytes(value)
        return [_value_to_ros2(base, v) for v in value]
    if type_name in _PRIMITIVES:
        return value
    if type_name in ("time", "duration"):
        from builtin_interfaces.msg import Duration, Time

        seconds = int(value // 1)
        nanos = min(999_999_999, round((value - seconds) * 1e9))
        return (Time if type_name == "time" else Duration)(sec=seconds, nanosec=nanos)
    return to_ros2(value)


def from_ros2(ros_msg: Any, msg_type: type[M_]) -> M_:
    """Our dataclass equal to rclpy instance `ros_msg`; MessageError when it cannot be."""
    values = []
    defaults = msg_type()
    for name, slot, their in _fields(msg_type, type(ros_msg)):
        if their is None:
            values.append(getattr(defaults, name))
        else:
            values.append(_value_from_ros2(slot, getattr(ros_msg, their)))
    return msg_type(*values)


def _value_from_ros2(type_name: str, value: Any) -> Any:
    if type_name.endswith("]"):
        base = type_name[: type_name.index("[")]
        if isinstance(value, bytes | bytearray):
            return tuple(value)
        return tuple(_value_from_ros2(base, v) for v in value)
    if type_name in _INTEGERS:
        if isinstance(value, bytes):  # a ROS 2 `byte`/`char` element
            return value[0]
        return int(value)
    if type_name in ("float32", "float64"):
        return float(value)
    if type_name in _PRIMITIVES:
        return value
    if type_name in ("time", "duration"):
        return float(value.sec) + float(value.nanosec) * 1e-9
    nested = Message.registry.get(type_name)
    if nested is None:
        raise MessageError(f"no message class for nested type {type_name}")
    return from_ros2(value, nested)
