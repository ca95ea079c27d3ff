"""What the ROS 1 and ROS 2 processes share: running their one node's asyncio loop.

A process owns the loop its node runs on (a `SimTimeLoop` under simulated time);
`run_forever` runs it until SIGTERM, SIGINT or `stop()`, then `shutdown()`, which
each adapter writes for its middleware.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import sys
import threading
from abc import ABC, abstractmethod
from collections.abc import Awaitable, Callable, Coroutine
from typing import Any, TypeVar

from cyborg.middleware.sim_loop import SimTimeLoop
from cyborg.node.api import Node

T = TypeVar("T")
HUNG_EXIT = 3
"""The exit status of a process whose shutdown hung (`LoopProcess.shutdown_limit`)."""


class LoopProcess(ABC):
    """One middleware process: its node and the loop it runs on."""

    loop: asyncio.AbstractEventLoop
    node: Node
    shutting_down: bool = False
    """Set once `run_forever` has begun to shut down: a second signal then changes nothing."""
    shutdown_limit: float = 10.0
    """Wall seconds `run_forever`'s shutdown may take before the process exits regardless
    (`HUNG_EXIT`): the shutdown ignores further signals, so a middleware that deadlocks in
    it (seen: Fast DDS 2.14 destroying an action server's service) would otherwise keep the
    process, its node in the graph, for ever once its launcher was gone."""

    @abstractmethod
    def shutdown(self) -> None: ...

    @property
    def simulated(self) -> bool:
        return isinstance(self.loop, SimTimeLoop)

    def run(self, coro: Coroutine[Any, Any, T]) -> T:
        return self.loop.run_until_complete(coro)

    def run_for(self, seconds: float) -> None:
        self.loop.run_until_complete(asyncio.sleep(seconds))

    def run_until(self, predicate: Callable[[], bool], timeout: float, poll: float = 0.005) -> bool:
        return self.loop.run_until_complete(self.node.wait_until(predicate, timeout, poll))

    def run_forever(self) -> None:
        """Run until SIGTERM or SIGINT (or `stop()`), then shut down."""
        for sig in (signal.SIGTERM, signal.SIGINT):
            with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):
                self.loop.add_signal_handler(sig, self.stop)
        try:
            self.loop.run_forever()
        finally:
            self.shutting_down = True
            watchdog = threading.Timer(self.shutdown_limit, self._exit_hung)
            watchdog.daemon = True
            watchdog.start()
            try:
                self.shutdown()
            finally:
                watchdog.cancel()

    def _exit_hung(self) -> None:
        """The shutdown did not end in time: leave now, saying so (no clean-up is left that
        could run: it is what hangs)."""
        print(
            f"cyborg: the shutdown did not finish within {self.shutdown_limit:g} s (the "
            "middleware hung in it); exiting",
            file=sys.stderr,
            flush=True,
        )
        os._exit(HUNG_EXIT)

    def stop(self) -> None:
        """Stop the loop; ignored once the shutdown runs (a second Ctrl-C, or SIGTERM after
        SIGINT, would stop the loop under the tasks' clean-up: 'Event loop stopped before
        Future completed')."""
        if self.shutting_down:
            return
        self.loop.call_soon_threadsafe(self.loop.stop)

    def _cancel_tasks(
        self,
        settle: Callable[[list[asyncio.Task[Any]]], Awaitable[Any]],
        *ignored: type[Exception],
    ) -> None:
        """Cancel the loop's tasks (unless it runs) and run `settle(pending)` to let them
        clean up, `ignored` errors of that run suppressed; tasks started while others were
        cancelled get a second round."""
        if self.loop.is_running():
            return
        for _ in range(2):
            pending = [t for t in asyncio.all_tasks(self.loop) if not t.done()]
            for task in pending:
                task.cancel()
            if pending:
                with contextlib.suppress(*ignored):
                    self.loop.run_until_complete(settle(pending))

    def _close_loop(self) -> None:
        """Finish the async generators and close the loop (unless it runs)."""
        if not self.loop.is_running():
            self.loop.run_until_complete(self.loop.shutdown_asyncgens())
            self.loop.close()
