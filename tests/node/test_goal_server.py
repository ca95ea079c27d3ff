"""The action server's goal policy and states (`ActionServerCore`), shared by every
middleware, driven directly on an asyncio loop with a transport that records."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Awaitable, Callable
from typing import Any

import pytest

from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.base import Message
from cyborg.msgs.cyborg_controller import (
    StateMachineAction,
    StateMachineFeedback,
    StateMachineGoal,
    StateMachineResult,
)
from cyborg.msgs.std_msgs import String
from cyborg.node.actions import ActionServerCore, InvalidGoalTransition, ServerGoal

S = GoalStatus


class Wire:
    """Records what the core sends: (goal id, status name, text) per status, and results."""

    def __init__(self) -> None:
        self.statuses: list[tuple[str, str, str]] = []
        self.results: list[tuple[str, str, Message]] = []
        self.feedback: list[tuple[str, Message]] = []
        self.ended: dict[str, ServerGoal[Any, Any, Any]] = {}

    def send_status(self, goal: ServerGoal[Any, Any, Any]) -> None:
        self.statuses.append((goal.goal_id, goal.status.name, goal.status_text))

    def send_feedback(self, goal: ServerGoal[Any, Any, Any], feedback: Message) -> None:
        self.feedback.append((goal.goal_id, feedback))

    def send_result(self, goal: ServerGoal[Any, Any, Any], result: Message) -> None:
        self.results.append((goal.goal_id, goal.status.name, result))
        self.ended[goal.goal_id] = goal

    def of(self, goal_id: str) -> list[str]:
        return [s for g, s, _ in self.statuses if g == goal_id]

    def outcome(self, goal_id: str) -> tuple[str, Message]:
        [(status, result)] = [(s, r) for g, s, r in self.results if g == goal_id]
        return status, result


Execute = Callable[[ServerGoal[Any, Any, Any]], Awaitable[Message | None]]


class Rig:
    def __init__(self, execute: Execute, cancel_by_task: bool = True) -> None:
        self.wire = Wire()
        self.tasks: list[asyncio.Task[Any]] = []
        self.core = ActionServerCore(
            "/server",
            StateMachineAction,
            execute,
            self.wire,
            self._spawn,
            logging.getLogger("test.goals"),
            cancel_by_task=cancel_by_task,
        )

    def _spawn(self, coro: Any, name: str) -> asyncio.Task[Any]:
        task = asyncio.get_running_loop().create_task(coro, name=name)
        self.tasks.append(task)
        return task

    def goal(self, goal_id: str, event: str = "e") -> ServerGoal[Any, Any, Any]:
        self.core.receive_goal(goal_id, StateMachineGoal(event=event), "/client", f"to {goal_id}")
        return self.core.goals.get(goal_id) or self.core.active  # type: ignore[return-value]


async def settle() -> None:
    for _ in range(5):
        await asyncio.sleep(0)


def run(test: Callable[[], Awaitable[None]]) -> None:
    """Run `test` on a fresh loop; an exception the loop only logs (in a done callback,
    say) fails the test."""
    errors: list[dict[str, Any]] = []

    async def main() -> None:
        asyncio.get_running_loop().set_exception_handler(lambda loop, ctx: errors.append(ctx))
        await test()
        await settle()

    asyncio.run(main())
    assert errors == []


async def forever(goal: ServerGoal[Any, Any, Any]) -> Message | None:
    await asyncio.Event().wait()
    return None


def test_a_goal_runs_and_succeeds_with_its_result() -> None:
    async def main() -> None:
        seen: list[ServerGoal[Any, Any, Any]] = []

        async def execute(goal: ServerGoal[Any, Any, Any]) -> Message:
            seen.append(goal)
            assert goal.is_active and not goal.done
            return StateMachineResult("succeeded", "done")

        rig = Rig(execute)
        rig.goal("g1", "hello")
        assert rig.core.active is not None and rig.core.active.goal_id == "g1"
        await settle()
        assert [g.goal.event for g in seen] == ["hello"]
        assert (seen[0].sender, seen[0].reply_to) == ("/client", "to g1")
        assert rig.wire.statuses == [("g1", "PENDING", ""), ("g1", "ACTIVE", "")]
        assert rig.tasks[0].get_name() == "/server:g1"
        assert seen[0].status_text == ""
        assert rig.wire.outcome("g1") == ("SUCCEEDED", StateMachineResult("succeeded", "done"))
        assert rig.core.goals == {} and rig.core.active is None
        assert seen[0].done and not seen[0].is_active

    run(main)


def test_a_plain_function_may_serve_as_execute() -> None:
    async def main() -> None:
        rig = Rig(lambda goal: StateMachineResult("succeeded", "sync"))  # type: ignore[arg-type,return-value]
        rig.goal("g1")
        await settle()
        assert rig.wire.outcome("g1") == ("SUCCEEDED", StateMachineResult("succeeded", "sync"))

    run(main)


def test_a_goal_of_the_wrong_type_is_rejected_without_running() -> None:
    async def main() -> None:
        ran: list[object] = []

        async def execute(goal: ServerGoal[Any, Any, Any]) -> None:
            ran.append(goal)

        rig = Rig(execute)
        rig.core.receive_goal("bad", String("x"), "/client", None)
        await settle()
        assert ran == [] and rig.wire.of("bad") == []
        assert rig.wire.outcome("bad") == ("REJECTED", StateMachineResult())
        assert rig.wire.ended["bad"].status_text == "expected cyborg_controller/StateMachineGoal"
        assert rig.core.active is None and rig.core.goals == {}

    run(main)


def test_a_new_goal_preempts_the_active_one_then_runs() -> None:
    async def main() -> None:
        rig = Rig(forever)
        first = rig.goal("g1")
        await settle()
        rig.goal("g2")
        assert first.status is S.PREEMPTING and first.cancel_requested.is_set()
        assert rig.core.pending is not None and rig.core.pending.goal_id == "g2"
        await settle()
        assert rig.wire.of("g1") == ["PENDING", "ACTIVE", "PREEMPTING"]
        assert rig.wire.outcome("g1")[0] == "PREEMPTED"
        assert first.status_text == "preempted by a newer goal"
        assert rig.wire.of("g2") == ["PENDING", "ACTIVE"]
        assert rig.core.active is not None and rig.core.active.goal_id == "g2"
        assert rig.core.pending is None

    run(main)


def test_a_cooperative_server_finishes_a_preempted_goal_itself_with_its_result() -> None:
    async def main() -> None:
        async def execute(goal: ServerGoal[Any, Any, Any]) -> Message:
            await goal.cancel_requested.wait()
            await asyncio.sleep(0)
            return StateMachineResult("preempted", "cleaned up")

        rig = Rig(execute, cancel_by_task=False)
        first = rig.goal("g1")
        await settle()
        rig.goal("g2")
        assert rig.tasks[0].cancelled() is False
        await settle()
        assert rig.wire.outcome("g1") == (
            "PREEMPTED",
            StateMachineResult("preempted", "cleaned up"),
        )
        assert first.done and first.status_text == "preempted by a newer goal"
        assert rig.core.active is not None and rig.core.active.goal_id == "g2"

    run(main)


def test_a_newer_pending_goal_recalls_the_older_pending_one() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        rig.goal("g1")
        await settle()
        older = rig.goal("g2")
        rig.goal("g3")
        assert older.status is S.RECALLED and older.status_text == "replaced by a newer goal"
        assert rig.wire.outcome("g2") == ("RECALLED", StateMachineResult())
        assert rig.core.pending is not None and rig.core.pending.goal_id == "g3"

    run(main)


def test_cancelling_a_pending_goal_recalls_it_and_it_never_runs() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        rig.goal("g1")
        await settle()
        rig.goal("g2")
        rig.core.receive_cancel("g2")
        assert [(s, t) for g, s, t in rig.wire.statuses if g == "g2"] == [
            ("PENDING", ""),
            ("RECALLING", "cancel requested"),
        ]
        assert rig.wire.outcome("g2") == ("RECALLED", StateMachineResult())
        assert rig.wire.ended["g2"].status_text == "canceled before it started"
        assert rig.core.pending is None and "g2" not in rig.core.goals
        rig.core.active.succeed()  # type: ignore[union-attr]
        await settle()
        assert rig.core.active is None and len(rig.tasks) == 1

    run(main)


def test_cancelling_the_active_goal_preempts_it() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        rig.core.receive_cancel("g1")
        assert goal.status is S.PREEMPTING and goal.status_text == "cancel requested"
        await settle()
        assert rig.wire.outcome("g1")[0] == "PREEMPTED"
        assert goal.status_text == "cancel requested"

    run(main)


def test_a_cancel_for_an_unknown_or_finished_goal_changes_nothing() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        rig.core.receive_cancel("nobody")
        assert goal.status is S.ACTIVE
        goal.succeed()
        sent = list(rig.wire.statuses)
        rig.core.receive_cancel("g1")
        assert rig.wire.statuses == sent and goal.status is S.SUCCEEDED

    run(main)


def test_a_second_cancel_while_preempting_sends_nothing_more() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        goal = rig.goal("g1")
        await settle()
        rig.core.receive_cancel("g1")
        rig.core.receive_cancel("g1")
        assert rig.wire.of("g1") == ["PENDING", "ACTIVE", "PREEMPTING"]
        assert goal.status is S.PREEMPTING

    run(main)


def test_cancel_all_recalls_the_pending_goal_and_preempts_the_active_one() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        active = rig.goal("g1")
        await settle()
        pending = rig.goal("g2")
        rig.core.receive_cancel_all()
        assert pending.status is S.RECALLED
        assert active.status is S.PREEMPTING

    run(main)


def test_an_execute_that_raises_aborts_its_goal_and_is_logged(
    caplog: pytest.LogCaptureFixture,
) -> None:
    async def main() -> None:
        async def execute(goal: ServerGoal[Any, Any, Any]) -> None:
            raise RuntimeError("boom")

        rig = Rig(execute)
        goal = rig.goal("g1")
        await settle()
        assert rig.wire.outcome("g1") == ("ABORTED", StateMachineResult())
        assert goal.status_text == "exception in execute: RuntimeError('boom')"
        assert rig.core.active is None

    with caplog.at_level(logging.ERROR, "test.goals"):
        run(main)
    [record] = [r for r in caplog.records if r.name == "test.goals"]
    assert record.getMessage() == "/server: execute failed: RuntimeError('boom')"
    assert record.exc_info is not None


def test_an_outcome_set_inside_execute_is_kept() -> None:
    async def main() -> None:
        async def execute(goal: ServerGoal[Any, Any, Any]) -> Message:
            goal.abort(StateMachineResult("aborted", "no way"), "gave up")
            return StateMachineResult("succeeded", "ignored")

        rig = Rig(execute)
        goal = rig.goal("g1")
        await settle()
        assert rig.wire.outcome("g1") == ("ABORTED", StateMachineResult("aborted", "no way"))
        assert goal.status_text == "gave up"
        assert not rig.tasks[0].cancelled()

    run(main)


def test_an_outcome_set_from_outside_stops_the_execute_task() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        goal.succeed(StateMachineResult("succeeded", "from outside"), "by hand")
        assert goal.status_text == "by hand"
        assert rig.wire.outcome("g1") == (
            "SUCCEEDED",
            StateMachineResult("succeeded", "from outside"),
        )
        await settle()
        assert rig.tasks[0].cancelled()
        assert rig.core.active is None and len(rig.wire.results) == 1

    run(main)


def test_preempted_from_active_passes_through_preempting() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        goal.preempted(StateMachineResult("preempted", "here"), text="stopped")
        assert rig.wire.statuses[-1] == ("g1", "PREEMPTING", "stopped")
        assert rig.wire.outcome("g1") == ("PREEMPTED", StateMachineResult("preempted", "here"))
        assert goal.status_text == "stopped"

    run(main)


def test_a_goal_cannot_finish_twice() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        goal.succeed()
        with pytest.raises(InvalidGoalTransition, match="goal g1 is already SUCCEEDED"):
            goal.abort()
        assert len(rig.wire.results) == 1

    run(main)


def test_a_transition_actionlib_does_not_allow_is_refused() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        rig.goal("g1")
        await settle()
        pending = rig.goal("g2")
        with pytest.raises(InvalidGoalTransition, match="g2 cannot go PENDING -> SUCCEEDED"):
            rig.core._set(pending, S.SUCCEEDED, "")
        assert pending.status is S.PENDING

    run(main)


def test_a_result_of_the_wrong_type_is_replaced_and_warned_about(
    caplog: pytest.LogCaptureFixture,
) -> None:
    async def main() -> None:
        async def execute(goal: ServerGoal[Any, Any, Any]) -> Message:
            return String("not a result")

        rig = Rig(execute)
        rig.goal("g1")
        await settle()
        assert rig.wire.outcome("g1") == ("SUCCEEDED", StateMachineResult())

    with caplog.at_level(logging.WARNING, "test.goals"):
        run(main)
    assert [r.getMessage() for r in caplog.records if r.name == "test.goals"] == [
        "/server: result of type String ignored, expected cyborg_controller/StateMachineResult"
    ]


def test_feedback_goes_out_only_while_the_goal_is_open() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        goal.publish_feedback(StateMachineFeedback("working", "1"))
        goal.succeed()
        goal.publish_feedback(StateMachineFeedback("working", "2"))
        assert rig.wire.feedback == [("g1", StateMachineFeedback("working", "1"))]

    run(main)


def test_close_recalls_the_pending_goal_and_takes_no_more() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        active = rig.goal("g1")
        await settle()
        pending = rig.goal("g2")  # g1 is preempting now, g2 waits for it
        rig.core.close()
        assert pending.status is S.RECALLED and pending.status_text == "server shutting down"
        assert rig.wire.outcome("g2") == ("RECALLED", StateMachineResult())
        assert rig.core.pending is None
        await settle()
        assert active.status is S.PREEMPTED
        assert rig.core.active is None and len(rig.tasks) == 1  # g2 never started
        rig.core.receive_goal("g3", StateMachineGoal(), "/client", None)
        assert "g3" not in rig.core.goals and rig.wire.of("g3") == []

    run(main)


def test_close_aborts_the_active_goal() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        active = rig.goal("g1")
        await settle()
        rig.core.close()
        await settle()
        assert active.status is S.ABORTED and active.status_text == "server shutting down"
        assert rig.wire.outcome("g1") == ("ABORTED", StateMachineResult())

    run(main)


def test_a_preempting_goal_whose_task_is_cancelled_at_shutdown_ends_preempted() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        goal = rig.goal("g1")
        await settle()
        rig.core.receive_cancel("g1")
        rig.core.close()
        await settle()
        assert goal.status is S.PREEMPTED and goal.status_text == "cancel requested"

    run(main)


def test_a_goal_cancelled_before_its_first_step_still_ends() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        rig.tasks[0].cancel()  # never stepped: only the done callback sees it
        await settle()
        assert goal.status is S.ABORTED and goal.status_text == "server shutting down"
        assert rig.core.active is None

    run(main)


def test_a_preempting_goal_cancelled_before_its_first_step_ends_preempted() -> None:
    async def main() -> None:
        rig = Rig(forever, cancel_by_task=False)
        goal = rig.goal("g1")
        rig.core.receive_cancel("g1")
        rig.tasks[0].cancel()
        await settle()
        assert goal.status is S.PREEMPTED and goal.status_text == "cancel requested"

    run(main)


def test_the_server_goal_names_itself() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        assert repr(goal) == "ServerGoal(g1, ACTIVE)"

    run(main)


def test_a_cooperative_server_goal_that_returns_unasked_succeeds() -> None:
    async def main() -> None:
        rig = Rig(lambda goal: StateMachineResult("succeeded", ""), cancel_by_task=False)  # type: ignore[arg-type,return-value]
        goal = rig.goal("g1")
        await settle()
        assert rig.wire.outcome("g1")[0] == "SUCCEEDED" and goal.status_text == ""

    run(main)


def test_by_default_a_preempt_cancels_the_execute_task() -> None:
    async def main() -> None:
        wire = Wire()
        tasks: list[asyncio.Task[Any]] = []

        def spawn(coro: Any, name: str) -> asyncio.Task[Any]:
            tasks.append(asyncio.get_running_loop().create_task(coro, name=name))
            return tasks[-1]

        core = ActionServerCore(
            "/server", StateMachineAction, forever, wire, spawn, logging.getLogger("t")
        )
        core.receive_goal("g1", StateMachineGoal(), "/client", None)
        await settle()
        core.receive_cancel("g1")
        await settle()
        assert tasks[0].cancelled() and wire.outcome("g1")[0] == "PREEMPTED"

    run(main)


def test_closing_a_server_with_no_goal() -> None:
    async def main() -> None:
        rig = Rig(forever)
        rig.core.close()
        assert rig.core.closed and rig.wire.statuses == [] and rig.wire.results == []

    run(main)


def test_a_finished_goal_leaves_the_server_idle() -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        goal.succeed()
        await settle()
        assert rig.core.active is None and rig.core.pending is None and len(rig.tasks) == 1

    run(main)


@pytest.mark.parametrize("outcome", ["succeed", "abort", "preempted"])
def test_an_outcome_without_a_text_has_an_empty_one(outcome: str) -> None:
    async def main() -> None:
        rig = Rig(forever)
        goal = rig.goal("g1")
        await settle()
        getattr(goal, outcome)()
        assert goal.done and goal.status_text == ""

    run(main)
