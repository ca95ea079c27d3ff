"""A goal as its client follows it (`ClientGoal`, `open_goal`), shared by every
middleware: only forward moves, a lost ACTIVE tolerated, callbacks that fail logged."""

from __future__ import annotations

import asyncio
import logging
import re
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.base import MessageError
from cyborg.msgs.cyborg_controller import (
    StateMachineAction,
    StateMachineFeedback,
    StateMachineGoal,
    StateMachineResult,
)
from cyborg.msgs.std_msgs import String
from cyborg.node.actions import ClientGoal, new_goal_id, open_goal

S = GoalStatus


class Clock:
    def __init__(self) -> None:
        self.t = 10.0

    def __call__(self) -> float:
        return self.t


def make(**kw: Any) -> tuple[ClientGoal[Any, Any, Any], Clock, list[ClientGoal[Any, Any, Any]]]:
    clock = Clock()
    cancels: list[ClientGoal[Any, Any, Any]] = []
    goal: ClientGoal[Any, Any, Any] = ClientGoal(
        "g1", StateMachineGoal(event="e"), cancels.append, clock, **kw
    )
    return goal, clock, cancels


def test_a_new_goal_is_pending_and_stamped() -> None:
    goal, _, _ = make()
    assert goal.status is S.PENDING and not goal.done and not goal.was_active
    assert goal.sent_at == 10.0
    assert (goal.active_at, goal.done_at, goal.cancel_sent_at) == (None, None, None)
    assert (goal.result, goal.feedback, goal.status_text) == (None, None, "")
    assert repr(goal) == "ClientGoal(g1, PENDING)"


def test_status_moves_forward_and_is_stamped_once_active() -> None:
    statuses: list[str] = []
    goal, clock, _ = make(on_status=lambda g: statuses.append(g.status.name))
    clock.t = 11.0
    goal.update_status(S.ACTIVE, "running")
    assert (goal.status, goal.status_text, goal.active_at) == (S.ACTIVE, "running", 11.0)
    assert goal.was_active
    clock.t = 12.0
    goal.update_status(S.PREEMPTING, "stopping")
    assert (goal.status, goal.active_at) == (S.PREEMPTING, 11.0)
    assert statuses == ["ACTIVE", "PREEMPTING"]


@pytest.mark.parametrize(
    ("first", "later"),
    [
        (S.ACTIVE, S.PENDING),
        (S.ACTIVE, S.RECALLING),
        (S.ACTIVE, S.ACTIVE),
        (S.PREEMPTING, S.ACTIVE),
        (S.RECALLING, S.PENDING),
        (S.RECALLING, S.RECALLING),
    ],
)
def test_a_stale_or_repeated_status_is_ignored(first: GoalStatus, later: GoalStatus) -> None:
    statuses: list[str] = []
    goal, _, _ = make(on_status=lambda g: statuses.append(g.status.name))
    goal.update_status(first, "first")
    goal.update_status(later, "later")
    assert (goal.status, goal.status_text) == (first, "first")
    assert statuses == [first.name]


def test_recalling_is_not_active() -> None:
    goal, _, _ = make()
    goal.update_status(S.RECALLING)
    assert goal.status is S.RECALLING and goal.active_at is None


def test_preempting_first_counts_as_having_been_active() -> None:
    goal, clock, _ = make()
    clock.t = 13.0
    goal.update_status(S.PREEMPTING)
    assert goal.active_at == 13.0


@pytest.mark.parametrize("terminal", [s for s in S if s.is_terminal])
def test_a_terminal_status_without_its_result_is_ignored(terminal: GoalStatus) -> None:
    goal, _, _ = make()
    goal.update_status(terminal)
    assert goal.status is S.PENDING and not goal.done


@pytest.mark.parametrize("outcome", [S.SUCCEEDED, S.ABORTED, S.PREEMPTED])
def test_an_outcome_without_a_seen_active_counts_as_active(outcome: GoalStatus) -> None:
    goal, clock, _ = make()
    clock.t = 14.0
    goal.update_result(outcome, StateMachineResult("x", "y"), "over")
    assert (goal.active_at, goal.done_at) == (14.0, 14.0)
    assert (goal.status, goal.status_text) == (outcome, "over")
    assert goal.result == StateMachineResult("x", "y") and goal.done


@pytest.mark.parametrize("outcome", [S.REJECTED, S.RECALLED, S.LOST])
def test_an_outcome_that_never_ran_leaves_it_never_active(outcome: GoalStatus) -> None:
    goal, _, _ = make()
    goal.update_result(outcome, None)
    assert goal.done and goal.active_at is None and not goal.was_active


def test_the_first_active_stamp_is_kept_at_the_result() -> None:
    goal, clock, _ = make()
    clock.t = 11.0
    goal.update_status(S.ACTIVE)
    clock.t = 15.0
    goal.update_result(S.SUCCEEDED, None)
    assert (goal.active_at, goal.done_at) == (11.0, 15.0)


def test_nothing_changes_a_finished_goal() -> None:
    statuses: list[str] = []
    fed: list[object] = []
    goal, _, cancels = make(
        on_status=lambda g: statuses.append(g.status.name), on_feedback=lambda g, f: fed.append(f)
    )
    goal.update_result(S.SUCCEEDED, StateMachineResult("a", "b"), "done")
    goal.update_status(S.ACTIVE)
    goal.update_result(S.ABORTED, None, "late")
    goal.update_feedback(StateMachineFeedback("late", ""))
    goal.cancel()
    assert (goal.status, goal.status_text, goal.result) == (
        S.SUCCEEDED,
        "done",
        StateMachineResult("a", "b"),
    )
    assert statuses == ["SUCCEEDED"] and fed == [] and goal.feedback is None and cancels == []
    assert goal.cancel_sent_at is None


def test_feedback_is_kept_and_handed_on() -> None:
    fed: list[tuple[ClientGoal[Any, Any, Any], object]] = []
    goal, _, _ = make(on_feedback=lambda g, f: fed.append((g, f)))
    goal.update_feedback(StateMachineFeedback("working", "1"))
    assert goal.feedback == StateMachineFeedback("working", "1")
    assert fed == [(goal, StateMachineFeedback("working", "1"))]


def test_failing_callbacks_are_logged_and_do_not_stop_the_goal(
    caplog: pytest.LogCaptureFixture,
) -> None:
    def boom(*args: object) -> None:
        raise RuntimeError("callback")

    goal, _, _ = make(on_status=boom, on_feedback=boom)
    with caplog.at_level(logging.ERROR, "cyborg.actions"):
        goal.update_feedback(StateMachineFeedback())
        goal.update_status(S.ACTIVE)
        goal.update_result(S.SUCCEEDED, None)
    assert goal.done
    messages = [(r.name, r.getMessage()) for r in caplog.records]
    assert messages == [
        ("cyborg.actions", "feedback callback failed"),
        ("cyborg.actions", "status callback failed"),
        ("cyborg.actions", "status callback failed"),
    ]
    assert all(r.exc_info for r in caplog.records)


def test_cancel_is_sent_once_and_stamped() -> None:
    goal, clock, cancels = make()
    clock.t = 16.0
    goal.cancel()
    clock.t = 17.0
    goal.cancel()
    assert cancels == [goal] and goal.cancel_sent_at == 16.0
    assert goal.status is S.PENDING  # the server answers; cancel changes no status


def test_lost_ends_the_goal_with_the_reason() -> None:
    goal, _, _ = make()
    goal.lost("server gone")
    assert (goal.status, goal.status_text, goal.result) == (S.LOST, "server gone", None)


def test_waiting_for_active_and_done() -> None:
    async def main() -> None:
        goal, _, _ = make()
        waiter = asyncio.ensure_future(goal.wait_active(5.0))
        await asyncio.sleep(0)
        assert not waiter.done()
        goal.update_status(S.ACTIVE)
        assert await waiter is True
        assert await goal.wait_done(0.01) is False  # times out: not done
        asyncio.get_running_loop().call_soon(goal.update_result, S.SUCCEEDED, None)
        assert await goal.wait_done(5.0) is True
        assert await goal.wait_active(0.01) is True  # it was active

    asyncio.run(main())


def test_a_goal_that_ends_without_running_was_never_active() -> None:
    async def main() -> None:
        goal, _, _ = make()
        asyncio.get_running_loop().call_soon(goal.update_result, S.RECALLED, None)
        assert await goal.wait_active(5.0) is False
        assert goal.done

    asyncio.run(main())


def test_a_timed_out_wait_reports_the_condition_at_that_time() -> None:
    async def main() -> None:
        goal, _, _ = make()
        assert await goal.wait_for(lambda: False, 0.01) is False
        flag = {"v": False}

        async def flip() -> None:
            await asyncio.sleep(0.005)
            flag["v"] = True  # no status change: the waiter only sees it at the timeout

        task = asyncio.ensure_future(flip())
        assert await goal.wait_for(lambda: flag["v"], 0.05) is True
        await task

    asyncio.run(main())


def test_goal_ids_are_unique_and_say_who_and_when() -> None:
    first, second = new_goal_id("/node", 1.5), new_goal_id("/node", 1.5)
    assert first != second
    assert re.fullmatch(r"/node-\d+-1\.500000", first)
    assert int(second.split("-")[1]) == int(first.split("-")[1]) + 1


def test_open_goal_enters_the_goal_and_prunes_finished_ones() -> None:
    goals: dict[str, ClientGoal[Any, Any, Any]] = {}
    clock = Clock()
    args = (StateMachineAction, StateMachineGoal(event="go"), "/me", clock, lambda g: None, goals)
    first = open_goal("/server", *args, None, None)
    second = open_goal("/server", *args, None, None)
    assert list(goals) == [first.goal_id, second.goal_id]
    assert first.goal == StateMachineGoal(event="go") and first.sent_at == 10.0
    assert first.goal_id.startswith("/me-") and first.goal_id.endswith("-10.000000")
    first.update_result(S.SUCCEEDED, None)
    third = open_goal("/server", *args, None, None)
    assert list(goals) == [second.goal_id, third.goal_id]


def test_open_goal_hands_on_the_callbacks() -> None:
    statuses: list[str] = []
    fed: list[object] = []
    cancels: list[ClientGoal[Any, Any, Any]] = []
    goal = open_goal(
        "/server",
        StateMachineAction,
        StateMachineGoal(),
        "/me",
        Clock(),
        cancels.append,
        {},
        lambda g, f: fed.append(f),
        lambda g: statuses.append(g.status.name),
    )
    goal.update_feedback(StateMachineFeedback("f", ""))
    goal.update_status(S.ACTIVE)
    assert fed == [StateMachineFeedback("f", "")] and statuses == ["ACTIVE"]
    goal.cancel()
    assert cancels == [goal]


def test_open_goal_refuses_a_goal_of_another_type() -> None:
    goals: dict[str, ClientGoal[Any, Any, Any]] = {}
    with pytest.raises(MessageError, match=r"^/server takes cyborg_controller/StateMachineGoal"):
        open_goal(
            "/server", StateMachineAction, String("x"), "/me", Clock(), print, goals, None, None
        )
    assert goals == {}


_NON_TERMINAL = [S.PENDING, S.RECALLING, S.ACTIVE, S.PREEMPTING]
_ORDER = {s: i for i, s in enumerate(_NON_TERMINAL)}


@given(st.lists(st.sampled_from(list(S)), max_size=12))
def test_status_never_moves_backwards(updates: list[GoalStatus]) -> None:
    goal, _, _ = make()
    seen = [goal.status]
    for status in updates:
        goal.update_status(status)
        seen.append(goal.status)
    assert all(s in _ORDER for s in seen)
    assert [_ORDER[s] for s in seen] == sorted(_ORDER[s] for s in seen)


def test_updates_without_a_text_have_an_empty_one() -> None:
    goal, _, _ = make()
    goal.update_status(S.ACTIVE, "running")
    goal.update_status(S.PREEMPTING)
    assert goal.status_text == ""
    goal.update_result(S.PREEMPTED, None)
    assert goal.status_text == ""


def test_waiting_for_active_gives_up_at_its_timeout() -> None:
    async def main() -> None:
        goal, _, _ = make()
        assert await goal.wait_active(0.01) is False
        assert not goal.done

    asyncio.run(main())
