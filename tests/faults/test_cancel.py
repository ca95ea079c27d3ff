"""Fault: a module that never answers a cancel.

Injected: the music module is replaced by one that keeps talking and swallows
every cancel. Expected recovery: the controller waits the state's
`preempt_timeout` (2 s), abandons the module, revokes its resources (its speech
is blocked by the speaker gatekeeper from then on) and enters the next state;
the system goes on as usual.
"""

from __future__ import annotations

import asyncio
import logging
from typing import Any

import pytest

from cyborg.msgs.cyborg_controller import StateMachineAction
from cyborg.msgs.std_msgs import String
from cyborg.names import TEXT_TO_SPEECH
from cyborg.node.actions import ServerGoal
from tests.faults.world import World


class StubbornMusic:
    """Says a line every second and ignores cancels."""

    def __init__(self, world: World) -> None:
        world.system.nodes["/cyborg_music"].kill()
        self.node = world.system.node("cyborg_music")
        self.pub = self.node.publisher(TEXT_TO_SPEECH, String)
        self.cancels = 0
        self.node.action_server("/cyborg_music/music", StateMachineAction, self.execute)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> None:
        line = 0
        while True:
            try:
                await asyncio.sleep(1.0)
                line += 1
                self.pub.publish(String(f"la la la {line}"))
            except asyncio.CancelledError:
                self.cancels += 1  # and carry on regardless


def test_a_module_that_ignores_cancel_is_abandoned_and_silenced(
    world: World, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    music = StubbornMusic(world)
    world.launcher.send_event("music_play")
    assert world.wait_state("music", 2)
    assert world.wait_said("la la la 2", 5)
    world.launcher.say("hello")  # the conversation module detects a conversation
    assert world.run_until_state_left("music", 5)
    left_after = world.watch.seen[-1]
    assert left_after.transition.to_states == ("conversation",)
    assert left_after.transition.preempt_duration >= 2.0  # waited its preempt_timeout
    assert music.cancels >= 1
    assert world.controller.stats.abandoned_modules == 1
    # the warning names the fix: the state's preempt_timeout, and how to set it
    warning = next(r.getMessage() for r in caplog.records if "abandoned" in r.getMessage())
    assert "state music" in warning and "preempt_timeout of 2 s" in warning
    assert "limits: {preempt_timeout: SECONDS}" in warning
    assert "cyborg_music" not in world.system.params["/state_resources"]["speaker"]
    heard_before = len(world.recorder.utterances)
    world.run(5.0)
    assert not any("la la la" in line for line in world.said_since(heard_before))
    gate = world.module("gatekeeper_speaker")
    assert gate.blocked["cyborg_music"] >= 3
    # and the system goes on: the conversation ends after the silence
    assert world.wait_state("idle", 60)
    world.assert_healthy()
