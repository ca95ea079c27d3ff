"""One leaf's runner on its own: goal, ACTIVE, outcome, limits and the bounded stop."""

from __future__ import annotations

import logging
from typing import Any

import pytest

from cyborg.behaviour.model import Limits, StateSpec
from cyborg.controller.runner import LeafRunner, Outcome, state_machine_client
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import StateMachineGoal
from tests.controller.scripted import Script, ScriptedModule

ACTION = "/cyborg_test/act"


class Leaf:
    """A runner for state `s` on the controller's node, with what it reported."""

    def __init__(
        self,
        system: EmbeddedSystem,
        script: Script | None,
        action: str = ACTION,
        **limits: float | None,
    ) -> None:
        self.system = system
        if script is not None:
            self.module = ScriptedModule(system.node("cyborg_test"), action, script)
        node = system.node("cyborg_controller")
        spec = StateSpec("s", "leaf", action=action, limits=Limits(**limits))  # type: ignore[arg-type]
        self.outcomes: list[Outcome] = []
        self.active: list[LeafRunner] = []
        self.runner = LeafRunner(node, spec, state_machine_client(node, action),
                                 self.outcomes.append, self.active.append)  # fmt: skip

    def start(self) -> Leaf:
        self.runner.start(StateMachineGoal("s", ""))
        return self

    def stop(self) -> tuple[float, bool]:
        return self.system.loop.run_until_complete(self.runner.stop())


def test_a_goal_that_succeeds_is_active_once_then_succeeded(system: EmbeddedSystem) -> None:
    leaf = Leaf(system, Script("succeed", after=1.0)).start()
    system.run_for(0.5)
    assert leaf.active == [leaf.runner] and leaf.outcomes == []
    system.run_for(1.0)
    assert leaf.active == [leaf.runner]  # ACTIVE once, not again on the result
    assert leaf.outcomes == [Outcome("succeeded", "s", leaf.runner.token, "")]


def test_an_aborted_goal_is_aborted_with_its_reason(system: EmbeddedSystem) -> None:
    leaf = Leaf(system, Script("abort", after=0.5)).start()
    system.run_for(1.0)
    assert leaf.outcomes == [
        Outcome("aborted", "s", leaf.runner.token, "goal aborted: scripted abort")
    ]


def test_a_crashed_module_s_goal_is_aborted_without_a_dangling_colon(
    system: EmbeddedSystem,
) -> None:
    leaf = Leaf(system, Script("raise", after=0.5)).start()
    system.run_for(1.0)
    (outcome,) = leaf.outcomes
    assert outcome.event == "aborted" and outcome.note.startswith("goal aborted")
    assert not outcome.note.endswith((":", " ")) and outcome.note == outcome.note.strip()


def test_a_missing_server_is_aborted_after_its_timeout_with_the_reason(
    system: EmbeddedSystem,
) -> None:
    leaf = Leaf(system, None, server_timeout=0.5).start()
    system.run_for(0.4)
    assert leaf.outcomes == []
    system.run_for(0.2)
    assert leaf.outcomes == [Outcome(
        "aborted", "s", leaf.runner.token,
        f"action server {ACTION} not reachable within 0.5 s",
    )]  # fmt: skip
    assert leaf.active == []


def test_a_state_past_its_max_duration_cancels_its_goal_and_is_aborted(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    leaf = Leaf(system, Script("run"), max_duration=2.0).start()
    with caplog.at_level(logging.WARNING):
        system.run_for(1.9)
        assert leaf.outcomes == []
        system.run_for(0.2)
        system.run_for(0.5)  # the cancelled goal's end is not a second outcome
    expired = Outcome("aborted", "s", leaf.runner.token, "exceeded max_duration 2 s")
    assert leaf.outcomes == [expired]
    assert leaf.module.cancelled == 1
    assert "state s exceeded its max_duration of 2 s: aborting its module" in caplog.messages


def test_an_outcome_before_the_max_duration_ends_the_deadline(system: EmbeddedSystem) -> None:
    leaf = Leaf(system, Script("succeed", after=0.5), max_duration=2.0).start()
    system.run_for(3.0)
    assert [o.event for o in leaf.outcomes] == ["succeeded"]


def test_a_stop_that_the_module_confirms_reports_the_wait_and_no_outcome(
    system: EmbeddedSystem,
) -> None:
    leaf = Leaf(system, Script("run", cancel_delay=0.3), max_duration=1.0).start()
    system.run_for(0.5)
    waited, confirmed = leaf.stop()
    assert confirmed and waited == pytest.approx(0.3, abs=0.05)
    assert leaf.runner.stopping and leaf.module.cancelled == 1
    system.run_for(2.0)  # past the max_duration: the stop ended the deadline
    assert leaf.outcomes == []


def test_a_module_that_ignores_the_cancel_is_abandoned_after_the_preempt_timeout(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    leaf = Leaf(system, Script("ignore_cancel", after=0.0), preempt_timeout=0.7).start()
    system.run_for(0.5)
    with caplog.at_level(logging.WARNING):
        waited, confirmed = leaf.stop()
    assert not confirmed and waited == pytest.approx(0.7, abs=0.05)
    assert caplog.messages == [
        "module of state s did not confirm the cancel within its preempt_timeout of 0.7 s:"
        " abandoned, its resources revoked; if the module checks for preemption less often,"
        " give the state a longer one (limits: {preempt_timeout: SECONDS})"
    ]
    assert leaf.outcomes == []


def test_a_stop_after_the_goal_ended_or_before_it_was_sent_waits_for_nothing(
    system: EmbeddedSystem,
) -> None:
    done = Leaf(system, Script("succeed", after=0.1)).start()
    system.run_for(0.5)
    assert done.stop() == (0.0, True)
    waiting = Leaf(system, None, "/cyborg_later/act", server_timeout=5.0).start()  # no server
    system.run_for(0.5)
    assert waiting.stop() == (0.0, True)
    assert waiting.runner.task is not None
    system.run_for(0.1)
    assert waiting.runner.task.done() and waiting.runner.goal is None  # cancelled, never sent
    system.run_for(6.0)
    assert waiting.outcomes == []


def test_a_leaf_without_a_module_only_waits(system: EmbeddedSystem) -> None:
    node = system.node("cyborg_controller")
    outcomes: list[Outcome] = []
    runner = LeafRunner(node, StateSpec("w", "leaf", limits=Limits(max_duration=1.0)), None,
                        outcomes.append)  # fmt: skip
    runner.start(StateMachineGoal("w", ""))
    system.run_for(2.0)
    assert runner.task is None and outcomes == []
    assert system.loop.run_until_complete(runner.stop()) == (0.0, True)


def test_each_runner_has_its_own_token_and_its_entry_time(system: EmbeddedSystem) -> None:
    system.run_for(1.5)
    first, second = Leaf(system, None), Leaf(system, None)
    assert second.runner.token > first.runner.token
    assert first.runner.entered_at == system.node("cyborg_controller").now()
    assert not first.runner.stopping and first.runner.goal is None and first.runner.task is None


def test_state_machine_clients_are_named_absolutely(system: EmbeddedSystem) -> None:
    node = system.node("cyborg_controller")
    assert state_machine_client(node, "cyborg_idle/idle").name == "/cyborg_idle/idle"
    assert state_machine_client(node, "/cyborg_idle/idle").name == "/cyborg_idle/idle"


def test_an_abort_without_a_reason_is_noted_without_a_dangling_colon(
    system: EmbeddedSystem,
) -> None:
    from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineResult

    async def execute(goal: Any) -> None:
        goal.abort(StateMachineResult("aborted", ""), "")

    system.node("cyborg_test").action_server(ACTION, StateMachineAction, execute)
    leaf = Leaf(system, None).start()
    system.run_for(0.5)
    assert [o.note for o in leaf.outcomes] == ["goal aborted"]


def test_a_stop_after_an_outcome_within_the_max_duration_is_quiet(system: EmbeddedSystem) -> None:
    leaf = Leaf(system, Script("succeed", after=0.2), max_duration=5.0).start()
    system.run_for(0.5)
    assert leaf.stop() == (0.0, True)
    assert [o.event for o in leaf.outcomes] == ["succeeded"]
