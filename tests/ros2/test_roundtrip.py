"""Two processes of the ROS 2 env exchange cyborg_controller messages, inside a private
network namespace (only `lo`), so no DDS traffic leaves the machine."""

from __future__ import annotations

import json
import shlex

from tests.ros2.conftest import HERE, Ros2Env, run_in_netns


def test_message_round_trip_between_two_processes(ros2_env: Ros2Env) -> None:
    py, script = shlex.quote(str(ros2_env.python)), shlex.quote(str(HERE / "roundtrip.py"))
    shell = (
        "ip -o link | cut -d: -f2 | tr -d ' ' | tr '\\n' ' '; echo; "
        f"{py} {script} listener & listener=$!; "
        f"{py} {script} talker 3; talker=$?; wait $listener; "
        'echo "talker=$talker listener=$?"'
    )
    done = run_in_netns(["sh", "-c", shell], timeout=150)
    lines = done.stdout.splitlines()
    assert lines[0].split() == ["lo"], done.stdout  # nothing but loopback in the namespace
    assert lines[-1] == "talker=0 listener=0", done.stdout + done.stderr
    pongs = [json.loads(line) for line in lines[1:-1]]
    assert len(pongs) == 3
    for pong in pongs:
        assert pong["sender"] == "roundtrip_listener"
        assert pong["event"].startswith("ev")
        assert (pong["from"], pong["to"]) == (["idle"], ["x"])
