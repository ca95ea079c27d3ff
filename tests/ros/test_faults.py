"""Fault over ROS 1: a module process killed mid-action (SIGKILL: no goodbye).

Injected: with the controller, idle and music each in its own process, the
music process is killed while its goal is active. Expected recovery: the
controller's client hears no status from the dead server, marks the goal LOST
within its status timeout, and the controller takes the outcome `aborted`
(music -> idle, the note naming the lost goal); a new music process then
serves the next music goal. Every transition seen on the wire is checked
against the controller's invariants.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from typing import Any

import pytest

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.behaviour.model import Behaviour
from cyborg.controller.invariants import (
    configuration_problems,
    resource_problems,
    transition_problems,
)
from cyborg.msgs.cyborg_controller import StateMachineAction, Transition
from cyborg.msgs.std_msgs import String

pytestmark = pytest.mark.ros
RECOVERY_LIMIT = 10.0  # wall seconds from the kill to the controller back in idle


def cyborg(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]


def problems(behaviour: Behaviour, seen: list[Transition]) -> list[str]:
    found: list[str] = []
    for before, t in zip([None, *seen], seen, strict=False):
        active = {a for leaf in t.to_states for a in (leaf, *behaviour.ancestors(leaf))}
        found += configuration_problems(behaviour, active)
        found += resource_problems(behaviour, t.to_states)
        found += transition_problems(behaviour, t)
        if t.from_states and before is not None and before.to_states != t.from_states:
            found.append(f"gap: {before.to_states} then {t.from_states}")
    return found


def test_a_module_process_killed_mid_action(ros: Any, peers: Any) -> None:
    behaviour = load_behaviour(default_behaviour_path())
    peers.command(cyborg("ros", "node", "idle"))
    music = peers.command(cyborg("ros", "node", "music"))
    peers.command(cyborg("ros", "node", "controller"))
    node = ros.node
    seen: list[Transition] = []
    sub = node.subscribe(
        "/cyborg_controller/transition", Transition, lambda m, i: seen.append(m), queue_size=1000
    )
    events = node.publisher("/cyborg_controller/register_event", String)
    probe = node.action_client("/cyborg_music/music", StateMachineAction)
    try:
        assert ros.run_until(lambda: any(t.to_states == ("idle",) for t in seen), 40.0)
        assert ros.run_until(lambda: events.subscriber_count() > 0, 10.0)
        assert ros.run(probe.wait_for_server(20.0))
        events.publish(String("music_play"))
        assert ros.run_until(lambda: seen[-1].to_states == ("music",), 10.0)
        ros.run_for(1.0)  # the music goal is active (its clip lasts 20 s)
        assert seen[-1].to_states == ("music",)

        killed = time.monotonic()
        os.killpg(music.proc.pid, signal.SIGKILL)
        assert ros.run_until(lambda: seen[-1].to_states == ("idle",), RECOVERY_LIMIT), seen[-1]
        took = time.monotonic() - killed
        last = seen[-1]
        assert (last.event, last.from_states) == ("aborted", ("music",))
        assert "lost" in last.note.lower(), last.note
        print(f"killed module -> controller back in idle in {took:.2f} s")

        # a new music process serves the next goal
        peers.command(cyborg("ros", "node", "music"))
        ros.run_for(0.5)
        assert ros.run(probe.wait_for_server(20.0))
        ros.run_for(1.0)
        events.publish(String("music_play"))
        assert ros.run_until(lambda: seen[-1].to_states == ("music",), 10.0)
        ros.run_for(3.0)
        assert seen[-1].to_states == ("music",)  # not lost again: the new process runs it
        assert problems(behaviour, seen) == []
    finally:
        sub.close()
        events.close()
        probe.close()
