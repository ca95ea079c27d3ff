"""The ROS 2 interfaces: built into the ROS 2 env, the same fields as the robot's ROS 1
types, Nav2's NavigateToPose with Nav2's type hash, and the env's name resolution (ROS 2
packages win over the ROS 1 ones, cyborg importable)."""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

from cyborg.middleware.ros2 import env as ros2env
from tests.ros2.conftest import Ros2Env

REPO = Path(__file__).resolve().parents[2]
ROS1 = REPO / "ros" / "cyborg_controller"
ROS2 = ros2env.interfaces_dir()

# ROS 1 field type -> what rclpy's get_fields_and_field_types() says for it
ROS2_SPELLING = {
    "string": "string",
    "float32": "float",
    "float64": "double",
    "string[]": "sequence<string>",
    "int32": "int32",
    "uint8": "uint8",
    "bool": "boolean",
}

# RIHS01 type hashes of Nav2's own definition: `rosidl hash` (rosidl_generator_type_description
# 4.9.5 from the Kilted wheels) run on nav2_msgs/action/NavigateToPose.action of
# ros-navigation/navigation2, branch kilted at 71a1d84f49dc48e226c96619188ee12054824ff3.
# Jazzy's file (branch jazzy at f4108e5b1c2bce804a1aa0c7be6673a8eb4a1501, which the
# project ships) lacks Kilted's four error-code constants and hashes the same: a type hash
# covers fields, not constants, so a Jazzy Nav2 and a Kilted cyborg meet on one type.
NAV2_HASHES = {
    f"nav2_msgs/action/NavigateToPose{suffix}": value
    for suffix, value in {
        "": "RIHS01_a56dba8a3234a1215e610180dc703ae25bbf406dded8b54887891c9732857eab",
        "_Goal": "RIHS01_22a9dffbd6733011220460bd52edbc7843c8fc86282d40bc7ad3ca176a9dec10",
        "_Result": "RIHS01_ddbff7fc6d1e51d774d5defdb8398a57cb23fa8709355002d676408bb4860b85",
        "_Feedback": "RIHS01_9ebc544c7d41bd8c6060b191bf9f5e4ddca6c2f61ee9e04fcb62ed5d67218a33",
        "_SendGoal": "RIHS01_a4fcb3bee1bf32e21a0e541a943b221aa0826996e2c98f079b47022b256f48b5",
    }.items()
}


def _ros1_fields(text: str) -> dict[str, str]:
    fields = {}
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            kind, name = line.split()[:2]
            fields[name] = ROS2_SPELLING[kind]
    return fields


def _ros1_types() -> dict[str, dict[str, str]]:
    """What the ROS 2 types must carry, read from the ROS 1 package's definitions."""
    types = {}
    for name in ("SystemState", "EmotionalState", "EmotionalFeedback", "Transition"):
        types[f"msg.{name}"] = _ros1_fields((ROS1 / "msg" / f"{name}.msg").read_text())
    request, response = (ROS1 / "srv" / "EmotionalStateService.srv").read_text().split("---")
    types["srv.EmotionalStateService.Request"] = _ros1_fields(request)
    types["srv.EmotionalStateService.Response"] = _ros1_fields(response)
    goal, result, feedback = (ROS1 / "action" / "StateMachine.action").read_text().split("---")
    types["action.StateMachine.Goal"] = _ros1_fields(goal)
    types["action.StateMachine.Result"] = _ros1_fields(result)
    types["action.StateMachine.Feedback"] = _ros1_fields(feedback)
    return types


FIELDS_SCRIPT = r"""
import importlib, json, sys
out = {}
for path in json.loads(sys.argv[1]):
    kind, name, *member = path.split(".")
    obj = getattr(importlib.import_module("cyborg_controller." + kind), name)
    for m in member:
        obj = getattr(obj, m)
    out[path] = obj.get_fields_and_field_types()
print(json.dumps(out))
"""


def test_cyborg_controller_types_have_the_ros1_fields(ros2_env: Ros2Env) -> None:
    wanted = _ros1_types()
    done = ros2_env.run(FIELDS_SCRIPT, json.dumps(sorted(wanted)))
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == wanted


def test_no_ros1_action_wrappers_shipped() -> None:
    # ROS 2 actions make their own goal/result/feedback messages
    assert not list((ROS2 / "cyborg_controller" / "msg").glob("StateMachine*.msg"))


ROUND_TRIP = r"""
from rclpy.serialization import serialize_message as ser, deserialize_message as de
from cyborg_controller.action import StateMachine
from cyborg_controller.msg import SystemState
from nav2_msgs.action import NavigateToPose
goal = StateMachine.Goal(previous_state="idle", event="go", current_state="x", order="o")
assert de(ser(goal), StateMachine.Goal) == goal
state = SystemState(event="e", from_system_state="a", to_system_state="b")
assert de(ser(state), SystemState) == state
nav = NavigateToPose.Goal(behavior_tree="bt.xml")
nav.pose.header.frame_id = "map"
nav.pose.pose.position.x = 1.5
assert de(ser(nav), NavigateToPose.Goal) == nav
fb = NavigateToPose.Feedback(number_of_recoveries=2, distance_remaining=0.5)
fb.navigation_time.sec = 3
assert de(ser(fb), NavigateToPose.Feedback) == fb
result = NavigateToPose.Result(error_code=105, error_msg="Failed to create a plan")
assert de(ser(result), NavigateToPose.Result) == result
# Jazzy's definition: Kilted added the codes 9000-9003 (names only, the same wire)
assert NavigateToPose.Result.NONE == 0 and not hasattr(NavigateToPose.Result, "TIMEOUT")
print(StateMachine.Impl.SendGoalService.__name__, NavigateToPose.Impl.GetResultService.__name__)
"""


def test_generated_types_import_and_serialize(ros2_env: Ros2Env) -> None:
    done = ros2_env.run(ROUND_TRIP)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["StateMachine_SendGoal", "NavigateToPose_GetResult"]


NAMES = r"""
import cyborg, cyborg_controller, std_msgs.msg
print(cyborg.__file__)
print(cyborg_controller.__file__)
print(std_msgs.msg.Header.get_fields_and_field_types())
"""


def test_ros2_packages_win_and_cyborg_is_importable(ros2_env: Ros2Env) -> None:
    done = ros2_env.run(NAMES)
    assert done.returncode == 0, done.stderr
    cyborg_file, controller_file, header = done.stdout.splitlines()
    import cyborg

    assert Path(cyborg_file) == Path(cyborg.__file__)  # the running cyborg, not a copy
    assert Path(controller_file).is_relative_to(ros2_env.venv)  # not src/cyborg_controller
    assert "seq" not in header and "stamp" in header  # ROS 2's std_msgs, not ROS 1's


def test_libraries_find_their_dependencies_without_env_vars(ros2_env: Ros2Env) -> None:
    ext = next((ros2_env.venv / "lib").glob("python3.*/site-packages"))
    libs = [
        *sorted((ros2_env.venv / "lib").glob("libcyborg_controller__rosidl_*.so")),
        *sorted(ext.glob("cyborg_controller/*_s__rosidl_typesupport_c.so")),
    ]
    assert len(libs) == 6  # five C libraries and the Python extension
    for lib in libs:
        dynamic = subprocess.run(
            ["readelf", "-d", str(lib)], capture_output=True, text=True, check=True
        ).stdout
        paths = re.findall(r"\((?:RUNPATH|RPATH)\).*\[(.*)\]", dynamic)
        assert paths and str(ros2_env.venv / "lib") in paths[0].split(":"), lib


HASH = r"""
import json, pathlib, subprocess, sys, os
out = pathlib.Path(sys.argv[2])
env = dict(os.environ, AMENT_PREFIX_PATH=sys.prefix)
subprocess.run([os.path.join(sys.prefix, "bin", "rosidl"), "hash", "-o", str(out), "-I",
                os.path.join(sys.prefix, "share"), "nav2_msgs",
                "action/NavigateToPose.action"], cwd=sys.argv[1], env=env, check=True,
               capture_output=True)
data = json.loads((out / "action" / "NavigateToPose.json").read_text())
print(json.dumps({h["type_name"]: h["hash_string"] for h in data["type_hashes"]}))
"""


def test_navigate_to_pose_has_nav2s_type_hash(ros2_env: Ros2Env, tmp_path: Path) -> None:
    done = ros2_env.run(HASH, str(ROS2 / "nav2_msgs"), str(tmp_path))
    assert done.returncode == 0, done.stderr
    hashes = json.loads(done.stdout)
    assert {name: hashes[name] for name in NAV2_HASHES} == NAV2_HASHES
    # and the built package carries the same hash
    built = json.loads(
        (ros2_env.venv / "share" / "nav2_msgs" / "action" / "NavigateToPose.json").read_text()
    )
    assert {h["type_name"]: h["hash_string"] for h in built["type_hashes"]}[
        "nav2_msgs/action/NavigateToPose"
    ] == NAV2_HASHES["nav2_msgs/action/NavigateToPose"]


def test_process_env_keeps_a_ros1_pythonpath_out(ros2_env: Ros2Env) -> None:
    # Debian's ROS 1 std_msgs lives in dist-packages: on PYTHONPATH it would shadow ROS 2's
    ros1 = {**os.environ, "PYTHONPATH": "/usr/lib/python3/dist-packages"}
    code = "import std_msgs.msg as m; print(hasattr(m.Header, 'get_fields_and_field_types'))"
    done = ros2_env.run(code, env=ros2env.process_env(ros1))
    assert (done.returncode, done.stdout.strip()) == (0, "True"), done.stderr
