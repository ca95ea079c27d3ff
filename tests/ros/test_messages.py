"""The generated cyborg_controller types: the robot's md5sums, up to date, and conversions."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.middleware.ros1.build.generated import PACKAGE, use_generated_classes
from cyborg.msgs.cyborg_controller import (
    EmotionalState,
    StateMachineGoal,
    SystemState,
    Transition,
)
from tests.ros.conftest import REPO

GENERATED = Path("src", "cyborg", "data", "ros1", "python", PACKAGE)

ROBOT_MD5 = {
    "SystemState": "33e4fca93c330d18c8a8d3b755c771c5",
    "EmotionalFeedback": "6f61bf537c02522f197246d02ded0f2c",
    "EmotionalState": "ff5f086e373f1e982e89fbc9298d99be",
    "StateMachineAction": "aba1823ad995835f5da8631bd349b082",
}


def test_md5sums_equal_the_robots() -> None:
    use_generated_classes()
    import cyborg_controller.msg as msg
    import cyborg_controller.srv as srv

    assert {name: getattr(msg, name)._md5sum for name in ROBOT_MD5} == ROBOT_MD5
    assert srv.EmotionalStateService._md5sum == "68da7087fb08817fd317a07916f3d49f"


def test_committed_files_are_up_to_date() -> None:
    from cyborg.middleware.ros1.build.genmsgs import check

    assert check(REPO) == []


def test_rosmsg_finds_the_types_through_the_overlay(tmp_path: Path) -> None:
    from cyborg.middleware.ros1.build.overlay import build_overlay

    overlay = build_overlay(tmp_path / "overlay", REPO)
    env = {  # what `cyborg ros env` exports, and nothing of the venv
        "ROS_PACKAGE_PATH": str(overlay),
        "PYTHONPATH": str(overlay / "python"),
        "PATH": "/usr/bin:/bin",
        "HOME": str(tmp_path),
    }
    out = subprocess.run(
        [sys.executable, "/usr/bin/rosmsg", "md5", "cyborg_controller/SystemState"],
        capture_output=True,
        text=True,
        env=env,
        timeout=30,
        check=False,
    )
    assert out.stdout.strip() == ROBOT_MD5["SystemState"], out.stderr
    show = subprocess.run(
        [sys.executable, "/usr/bin/rosmsg", "show", "cyborg_controller/StateMachineActionGoal"],
        capture_output=True,
        text=True,
        env=env,
        timeout=30,
        check=False,
    )
    assert "actionlib_msgs/GoalID goal_id" in show.stdout, show.stderr


def test_debian_tools_find_the_classes_after_ros_env(tmp_path: Path) -> None:
    """`eval "$(cyborg ros env)"` is the one step the README gives before Debian's own
    rostopic/rosservice: they run under /usr/bin/python3 (not the venv) and load a type's
    class by importing `<package>.msg`, so that import must succeed there."""
    lookup = (
        "import roslib.message as m; "
        "print(m.get_message_class('cyborg_controller/SystemState')._md5sum); "
        "print(m.get_service_class('cyborg_controller/EmotionalStateService')._md5sum)"
    )
    ros_env = f"{sys.executable} -m cyborg.cli.main ros env"
    script = f'eval "$({ros_env})" && exec /usr/bin/python3 -c "{lookup}"'
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "CYBORG_HOME": str(tmp_path / "home")}
    out = subprocess.run(
        ["sh", "-c", script], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=60
    )
    assert out.stdout.split() == [ROBOT_MD5["SystemState"], "68da7087fb08817fd317a07916f3d49f"], (
        out.stderr
    )


text = st.text(max_size=20)
f32 = st.floats(width=32, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(
    st.builds(SystemState, text, text, text),
    st.builds(EmotionalState, text, text, f32, f32, f32),
    st.builds(StateMachineGoal, text, text, text, text),
    st.builds(
        Transition,
        text,
        text,
        st.tuples(text),
        st.lists(text, max_size=3).map(tuple),
        st.floats(allow_nan=False),
    ),
)
def test_conversion_round_trips_through_the_wire(
    state: SystemState, emotion: EmotionalState, goal: StateMachineGoal, transition: Transition
) -> None:
    from io import BytesIO

    from cyborg.middleware.ros1.convert import from_ros, to_ros

    for msg in (state, emotion, goal, transition):
        buffer = BytesIO()
        to_ros(msg).serialize(buffer)
        wire = type(to_ros(msg))()
        wire.deserialize(buffer.getvalue())
        assert from_ros(wire, type(msg)) == msg


def test_a_nan_survives_conversion() -> None:
    from cyborg.middleware.ros1.convert import from_ros, to_ros

    back = from_ros(to_ros(EmotionalState("a", "b", math.nan, 0.0, 0.0)), EmotionalState)
    assert math.isnan(back.current_pleasure)


def test_check_reports_stale_and_missing_files(tmp_path: Path) -> None:
    import shutil

    from cyborg.middleware.ros1.build.genmsgs import check, generate

    shutil.copytree(REPO / "ros", tmp_path / "ros")
    shutil.copytree(REPO / GENERATED, tmp_path / GENERATED)
    assert check(tmp_path) == []
    definition = tmp_path / "ros" / "cyborg_controller" / "msg" / "SystemState.msg"
    definition.write_text(definition.read_text() + "string extra\n")
    (tmp_path / GENERATED / "srv" / "_EmotionalStateService.py").unlink()
    stale = {p.name for p in check(tmp_path)}
    assert {"_SystemState.py", "_EmotionalStateService.py"} <= stale
    generate(tmp_path)
    assert check(tmp_path) == []
