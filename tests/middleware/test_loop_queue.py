"""A subscription's bounded queue (`DropOldest`) and its hand-off to the loop
(`LoopQueue`), shared by every middleware."""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cyborg.middleware.loop_queue import DropOldest, LoopQueue

LOG = logging.getLogger("test.queue")


def test_the_queue_keeps_exactly_its_size_and_drops_the_oldest() -> None:
    queue: DropOldest[int] = DropOldest("/t", 3, LOG)
    for i in range(3):
        queue.append(i)
    assert list(queue.items) == [0, 1, 2] and queue.dropped == 0
    queue.append(3)
    assert list(queue.items) == [1, 2, 3] and queue.dropped == 1


@pytest.mark.parametrize("size", [0, -5, 1])
def test_a_size_below_one_is_one(size: int) -> None:
    queue: DropOldest[int] = DropOldest("/t", size, LOG)
    queue.append(1)
    queue.append(2)
    assert queue.size == 1 and list(queue.items) == [2] and queue.dropped == 1


def test_drops_are_warned_about_at_1_10_100_1000_and_every_10000(
    caplog: pytest.LogCaptureFixture,
) -> None:
    queue: DropOldest[int] = DropOldest("/slow", 1, LOG)
    with caplog.at_level(logging.WARNING, "test.queue"):
        for i in range(20_002):
            queue.append(i)
    assert queue.dropped == 20_001
    assert [r.getMessage() for r in caplog.records] == [
        f"/slow: subscriber too slow, {n} messages dropped"
        for n in (1, 10, 100, 1000, 10_000, 20_000)
    ]


@given(st.integers(1, 8), st.lists(st.integers(), max_size=40))
def test_the_newest_items_are_kept_in_order_and_the_rest_counted(
    size: int, items: list[int]
) -> None:
    queue: DropOldest[int] = DropOldest("/t", size, LOG)
    for item in items:
        queue.append(item)
    assert list(queue.items) == items[-size:]
    assert queue.dropped == max(0, len(items) - size)


class Loop:
    """Collects what the queue schedules; `turn()` runs it as the loop would."""

    def __init__(self) -> None:
        self.scheduled: list[Callable[[], None]] = []

    def schedule(self, call: Callable[[], None]) -> None:
        self.scheduled.append(call)

    def turn(self) -> None:
        calls, self.scheduled = self.scheduled, []
        for call in calls:
            call()


def make(size: int = 5) -> tuple[LoopQueue[int], Loop, list[int]]:
    loop, got = Loop(), []
    return LoopQueue("/t", size, LOG, loop.schedule, got.append), loop, got


def test_one_drain_is_scheduled_per_batch() -> None:
    queue, loop, got = make()
    assert queue.closed is False
    for i in range(3):
        queue.put(i)
    assert len(loop.scheduled) == 1 and got == []
    loop.turn()
    assert got == [0, 1, 2] and not queue.items
    queue.put(3)
    assert len(loop.scheduled) == 1  # a new batch asks again
    loop.turn()
    assert got == [0, 1, 2, 3]


def test_a_full_queue_hands_over_only_the_newest_and_names_its_topic(
    caplog: pytest.LogCaptureFixture,
) -> None:
    queue, loop, got = make(size=2)
    with caplog.at_level(logging.WARNING, "test.queue"):
        for i in range(5):
            queue.put(i)
    loop.turn()
    assert got == [3, 4] and queue.dropped == 3
    assert caplog.messages == ["/t: subscriber too slow, 1 messages dropped"]


def test_closing_stops_delivery_even_within_a_batch() -> None:
    loop = Loop()
    got: list[int] = []
    holder: list[LoopQueue[int]] = []

    def deliver(item: int) -> None:
        got.append(item)
        if item == 1:
            holder[0].close()

    queue: LoopQueue[int] = LoopQueue("/t", 5, LOG, loop.schedule, deliver)
    holder.append(queue)
    for i in range(4):
        queue.put(i)
    loop.turn()
    assert got == [0, 1] and queue.closed


def test_what_waits_behind_a_slow_delivery_stays_in_the_bounded_queue() -> None:
    """Items that arrive while one is delivered push out the oldest waiting ones: the
    subscriber gets the newest `size`, never a batch taken out beside the queue."""
    loop = Loop()
    got: list[int] = []
    holder: list[LoopQueue[int]] = []

    def deliver(item: int) -> None:
        got.append(item)
        if item == 0:  # busy with the first while ten more arrive
            for i in range(10, 20):
                holder[0].put(i)

    queue: LoopQueue[int] = LoopQueue("/t", 3, LOG, loop.schedule, deliver)
    holder.append(queue)
    for i in range(3):
        queue.put(i)
    loop.turn()
    assert got == [0, 17, 18] and queue.dropped == 9
    assert len(loop.scheduled) == 1  # the newcomer waits for the next turn of the loop
    loop.turn()
    assert got == [0, 17, 18, 19] and not loop.scheduled


def test_close_empties_the_queue() -> None:
    queue, loop, got = make()
    queue.put(1)
    queue.close()
    assert queue.closed and not queue.items
    loop.turn()
    assert got == []


def test_items_put_from_many_threads_all_arrive_once() -> None:
    queue, loop, got = make(size=10_000)

    def producer(base: int) -> None:
        for i in range(500):
            queue.put(base + i)

    threads = [threading.Thread(target=producer, args=(k * 1000,)) for k in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    loop.turn()
    assert sorted(got) == sorted(k * 1000 + i for k in range(4) for i in range(500))
    assert queue.dropped == 0
