"""The controller's exact limits: the event queue filled to its bound, a stale outcome of an
earlier visit to a state, and the default preempt_timeout (digest section 4)."""

from __future__ import annotations

import pytest

from cyborg.behaviour.model import Limits
from cyborg.controller.node import ControllerNode
from cyborg.controller.runner import Outcome
from cyborg.middleware.embedded import EmbeddedSystem
from tests.controller.scripted import Script
from tests.controller.test_controller import FLAT, Rig, build


def controller_with(system: EmbeddedSystem, queue_limit: int) -> ControllerNode:
    """A controller that is not started: nothing takes events off its queue."""
    return ControllerNode(
        system.node("cyborg_controller"), build(FLAT, "idle"), queue_limit=queue_limit
    )


def test_the_event_queue_holds_exactly_its_limit(system: EmbeddedSystem) -> None:
    controller = controller_with(system, 7)
    for i in range(10):  # the loop is not running: nothing is taken off the queue
        controller.post("music_play", sender=f"user{i}")
    assert controller.queue_length == 7
    assert controller.stats.max_queue == 7
    assert controller.stats.dropped_malformed == 3  # the three that found it full


def test_a_full_queue_still_takes_a_module_outcome(system: EmbeddedSystem) -> None:
    """An outcome is the end of a running goal: dropping it would leave the state stuck."""
    controller = controller_with(system, 2)
    controller.post("music_play")
    controller.post("talk")
    controller._post_outcome(Outcome("succeeded", "music", 1, "done"))
    assert controller.queue_length == 3
    assert controller.stats.dropped_malformed == 0


def test_a_stale_outcome_from_an_earlier_visit_is_ignored(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.1)
    rig.send("music_play")
    rig.run(0.5)
    first = rig.controller._runners["music"]
    rig.send("talk", "joke")  # music -> conversation -> music again: a new run of music
    rig.run(0.5)
    assert rig.path()[-2:] == [("talk", "conversation"), ("joke", "music")]
    second = rig.controller._runners["music"]
    assert second is not first
    # the first visit's goal reports its end only now (it sat in the queue meanwhile)
    rig.controller._post_outcome(Outcome("succeeded", "music", first.token, "late"))
    rig.run(0.5)
    assert rig.state == ("music",)
    assert rig.path()[-1] == ("joke", "music")
    # the current visit's own outcome still counts
    rig.controller._post_outcome(Outcome("succeeded", "music", second.token, "now"))
    rig.run(0.5)
    assert rig.path()[-1] == ("succeeded", "idle")


def test_the_default_preempt_timeout_is_two_seconds(system: EmbeddedSystem) -> None:
    assert Limits().preempt_timeout == 2.0
    # conversation sets no limits: a module ignoring its cancel is abandoned after 2 s
    rig = Rig(system, conversation=Script("ignore_cancel", after=0.0))
    rig.run(0.1)
    rig.send("talk")
    rig.run(1.0)
    assert rig.state == ("conversation",)
    rig.send("bye")
    rig.run(1.95)
    assert rig.state == ("conversation",)  # still waiting for the cancel to be confirmed
    rig.run(0.1)
    assert rig.state == ("idle",)
    assert rig.controller.stats.abandoned_modules == 1
    assert rig.transitions[-1].preempt_duration == pytest.approx(2.0, abs=0.01)


def test_each_module_that_never_confirms_its_cancel_is_counted_abandoned(
    system: EmbeddedSystem,
) -> None:
    stubborn = Script("ignore_cancel", after=0.0)
    rig = Rig(system, music=stubborn, conversation=stubborn)
    rig.run(0.5)
    rig.send("music_play")
    rig.run(0.5)
    assert rig.controller.stats.abandoned_modules == 0
    rig.send("talk")  # music ignores the cancel: after its preempt_timeout it is left
    rig.run(3.0)
    assert rig.state == ("conversation",)
    assert rig.controller.stats.abandoned_modules == 1
    rig.send("bye")  # and so does the conversation
    rig.run(5.0)
    assert rig.state == ("idle",)
    assert rig.controller.stats.abandoned_modules == 2


def test_shutdown_cancels_the_running_goal_and_posts_no_outcome(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.5)
    rig.send("music_play")
    rig.run(0.5)
    task = rig.controller.start()  # the running task (start is idempotent)
    rig.controller.shutdown()
    rig.run(1.0)
    assert rig.modules["music"].cancelled == 1  # the module was told
    assert task.done()  # the controller's loop ended
    assert rig.path()[-1] == ("music_play", "music")  # its cancel posted no transition
    assert rig.controller.queue_length == 0  # nor an outcome waiting for one


def test_shutdown_before_start_is_harmless(system: EmbeddedSystem) -> None:
    controller = controller_with(system, 5)
    controller.shutdown()
    system.run_for(0.1)
    assert controller.queue_length == 0
