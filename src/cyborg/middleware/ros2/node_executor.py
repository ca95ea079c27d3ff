"""One rclpy node's executor, on its own thread, with the node's callback groups.

Every rclpy node of a process gets its own (`Ros2Process` makes one per node): rclpy's
`SingleThreadedExecutor` rebuilds its wait set in Python from every entity of every node
it holds on each wake, so one executor for a composed process's fifteen nodes cost
about 1.2 ms a wake against 0.16 ms for one node (measured on Jazzy and Kilted, one
guard condition triggered 300 times). With one executor per node a message costs what
its own node holds, as in a process of its own; the threads wait in rcl (the GIL free).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import threading
from typing import Any

from cyborg.middleware.ros2.spin import spin_until_shutdown


class NodeExecutor:
    """One rclpy node with its executor, spinner thread and callback groups.

    `in_order` keeps a node's messages in their order (one at a time); `reentrant` lets
    service and action coroutines wait for the loop without holding the others up."""

    def __init__(self, context: Any, rcl: Any) -> None:
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup

        from cyborg.middleware.ros2.writer_info import executor_class

        self.context = context
        self.rcl = rcl
        """The rclpy node this executor spins (the process destroys it)."""
        self.in_order = MutuallyExclusiveCallbackGroup()
        self.reentrant = ReentrantCallbackGroup()
        self.executor = executor_class()(context=context)
        self.executor.add_node(rcl)
        self.thread = threading.Thread(
            target=spin_until_shutdown,
            args=(self.executor, context),
            name=f"rclpy executor {rcl.get_fully_qualified_name()}",
            daemon=True,
        )
        self.thread.start()

    def future(self) -> Any:
        """An rclpy future a coroutine of this node awaits and another thread completes."""
        from rclpy.task import Future

        return Future(executor=self.executor)

    def settle(self, future: Any, outcome: concurrent.futures.Future[Any] | Any) -> None:
        """Complete `future` (from any thread) with a value, or with a finished
        `concurrent.futures.Future`'s result or error, and wake this executor: rclpy
        resumes a waiting coroutine only when the executor running it wakes."""
        if future.done():
            return
        if isinstance(outcome, concurrent.futures.Future):
            if outcome.cancelled():
                future.set_exception(concurrent.futures.CancelledError())
            elif outcome.exception() is not None:
                future.set_exception(outcome.exception())
            else:
                future.set_result(outcome.result())
        else:
            future.set_result(outcome)
        with contextlib.suppress(Exception):  # shutting down: nothing waits any more
            self.executor.wake()

    def shutdown(self) -> None:
        """Stop spinning (the node is destroyed after, by its process)."""
        with contextlib.suppress(Exception):
            self.executor.shutdown(timeout_sec=2.0)

    def join(self, timeout: float) -> None:
        """Wait (at most `timeout`) for the spinner to end: after the context is shut down,
        so a callback still running is not cut off by the interpreter's exit."""
        self.thread.join(timeout=timeout)
