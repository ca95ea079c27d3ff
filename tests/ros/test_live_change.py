"""Changing the running behaviour on ROS 1 with `cyborg behaviour apply|undo`, as a user.

The waver runs as its own node but its state is not in the controller's behaviour; the
operator adds it while the robot is in a conversation. The conversation's goal carries on
(no state change), "can you wave?" then takes the new transition; undo is refused while
the robot is in the state it would remove, and applied once it has left.
"""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import pytest

from cyborg import names
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from tests.ros.conftest import REPO, ros_env

pytestmark = pytest.mark.ros
WAVER = REPO / "examples" / "node_api_module"
DEFAULT = REPO / "src" / "cyborg" / "data" / "behaviours" / "default.yaml"


def _cyborg(master: str, tmp: Any, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cyborg.cli.main", "behaviour", *args],
        env=ros_env(master, tmp), capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip


@pytest.mark.timeout(180)
def test_a_state_added_with_behaviour_apply_takes_the_next_event(
    ros: Any, peers: Any, master: str, ros_tmp: Any
) -> None:
    peers.command([sys.executable, "-m", "cyborg.cli.main", "ros", "node", "idle"])
    peers.command([sys.executable, "-m", "cyborg.cli.main", "ros", "node", "conversation"])
    peers.command([sys.executable, "-m", "cyborg.cli.main", "ros", "node",
                   f"cyborg_waver={WAVER / 'waver.py'}:start"])  # fmt: skip
    controller = peers.command([sys.executable, "-m", "cyborg.cli.main", "ros", "node",
                                "controller"])  # fmt: skip
    states: list[SystemState] = []
    node = ros.node
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, _i: states.append(m))
    speech = node.publisher(names.TEXT_FROM_SPEECH, String)
    assert ros.run_until(lambda: any(s.to_system_state == "idle" for s in states), 60.0)
    assert ros.run_until(lambda: speech.subscriber_count() >= 2, 10.0)  # conversation, waver
    ros.run_for(1.0)
    speech.publish(String("Hello"))
    assert ros.run_until(lambda: states[-1].to_system_state == "conversation", 20.0), states
    ros.run_for(1.0)
    seen = len(states)

    broken = ros_tmp / "broken.yaml"
    broken.write_text("version: 1\nstates:\n  waving: {action: cyborg_waver/wave}\n")
    run = _cyborg(master, ros_tmp, "apply", str(DEFAULT), "--add", str(broken))
    assert run.returncode == 1 and f"{broken}:3" in run.stderr, run.stderr
    assert "nothing was sent" in run.stderr

    run = _cyborg(master, ros_tmp, "apply", str(DEFAULT), "--add", str(WAVER / "waver.yaml"))
    assert run.returncode == 0, run.stdout + run.stderr + controller.output()[-2000:]
    assert "+ state waving" in run.stdout and "active conversation" in run.stdout, run.stdout
    ros.run_for(1.0)
    assert len(states) == seen  # the conversation's goal carried on through the change

    speech.publish(String("Can you wave?"))
    assert ros.run_until(lambda: any(s.to_system_state == "waving" for s in states), 10.0)
    entered = next(s for s in states if s.to_system_state == "waving")
    assert (entered.event, entered.from_system_state) == ("waver_wave", "conversation")

    # the waver waits about 5 s for its line to be spoken (no text-to-speech here)
    refused = _cyborg(master, ros_tmp, "undo")
    assert refused.returncode == 1, refused.stdout
    assert "the active state waving is not in the new behaviour" in refused.stderr
    assert ros.run_until(lambda: states[-1].to_system_state != "waving", 30.0)
    undone = _cyborg(master, ros_tmp, "undo")
    assert undone.returncode == 0, undone.stdout + undone.stderr
    assert "- state waving" in undone.stdout
