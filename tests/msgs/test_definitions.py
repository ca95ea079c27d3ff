"""One source for the robot's types: the definitions in ros/cyborg_controller.

The Python classes every adapter sends (`cyborg.msgs.cyborg_controller`) carry the fields
of those files, name, type and order; the ROS 2 package's definitions are those files
(links into the ROS package), not copies that could drift. A field added to a .msg file
and not to its class fails here, with no ROS installed.
"""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import pytest

from cyborg.msgs import cyborg_controller as types
from cyborg.msgs.base import Message

REPO = Path(__file__).resolve().parents[2]
ROS1 = REPO / "ros" / "cyborg_controller"
ROS2 = REPO / "src" / "cyborg" / "data" / "ros2" / "cyborg_controller"


def _fields(text: str) -> list[tuple[str, str]]:
    """(name, type) of each field of one definition part, comments and constants left out."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line and "=" not in line:
            kind, name = line.split()[:2]
            out.append((name, kind))
    return out


def _definitions() -> dict[str, list[tuple[str, str]]]:
    """Class name -> fields, read from the .msg, .srv and .action files."""
    found = {}
    for name in ("SystemState", "EmotionalState", "EmotionalFeedback", "Transition"):
        found[name] = _fields((ROS1 / "msg" / f"{name}.msg").read_text())
    request, response = (ROS1 / "srv" / "EmotionalStateService.srv").read_text().split("---")
    found["EmotionalStateServiceRequest"] = _fields(request)
    found["EmotionalStateServiceResponse"] = _fields(response)
    parts = (ROS1 / "action" / "StateMachine.action").read_text().split("---")
    for part, text in zip(("Goal", "Result", "Feedback"), parts, strict=True):
        found[f"StateMachine{part}"] = _fields(text)
    return found


@pytest.mark.parametrize("name", sorted(_definitions()))
def test_the_python_class_has_the_fields_of_its_definition(name: str) -> None:
    cls: type[Message] = getattr(types, name)
    ours = list(zip((f.name for f in fields(cls)), cls._slot_types, strict=True))
    assert ours == _definitions()[name]
    assert cls._type == f"cyborg_controller/{name}"


def test_every_class_of_the_module_has_a_definition() -> None:
    classes = {
        name
        for name, obj in vars(types).items()
        if isinstance(obj, type) and issubclass(obj, Message) and obj.__module__ == types.__name__
    }
    assert classes == set(_definitions())


def test_the_ros2_package_definitions_are_the_ros_packages_files() -> None:
    definitions = sorted(p for p in ROS2.rglob("*") if p.suffix in {".msg", ".srv", ".action"})
    assert [p.relative_to(ROS2).as_posix() for p in definitions] == [
        "action/StateMachine.action",
        "msg/EmotionalFeedback.msg",
        "msg/EmotionalState.msg",
        "msg/SystemState.msg",
        "msg/Transition.msg",
        "srv/EmotionalStateService.srv",
    ]
    for path in definitions:
        # a link, so an edit of the ROS package's file is the ROS 2 package's edit too
        assert path.is_symlink(), f"{path} is a copy: link it to {ROS1 / path.relative_to(ROS2)}"
        assert path.resolve() == (ROS1 / path.relative_to(ROS2)).resolve()
