"""A process's loop shuts down once, whatever signals arrive during its clean-up."""

from __future__ import annotations

import asyncio
import os
import signal

from cyborg.middleware.loop_process import LoopProcess


class _Process(LoopProcess):
    """A loop with one task that takes a moment to clean up, as a node's tasks do."""

    def __init__(self) -> None:
        self.loop = asyncio.new_event_loop()
        self.node = None  # type: ignore[assignment]  # not used by run_forever
        self.cleaned = False
        self.loop.create_task(self._work())

    async def _work(self) -> None:
        try:
            await asyncio.sleep(3600)
        except asyncio.CancelledError:
            os.kill(os.getpid(), signal.SIGTERM)  # a second signal, during the clean-up
            await asyncio.sleep(0.1)
            self.cleaned = True
            raise

    def shutdown(self) -> None:
        self._cancel_tasks(lambda pending: asyncio.wait(pending, timeout=1.0))
        self.loop.close()


def test_a_second_signal_during_the_shutdown_does_not_break_it() -> None:
    process = _Process()
    process.loop.call_later(0.05, lambda: os.kill(os.getpid(), signal.SIGINT))
    process.run_forever()  # before: RuntimeError('Event loop stopped before Future completed.')
    assert process.cleaned


HANGS = """
import asyncio, os, signal, time
from cyborg.middleware.loop_process import LoopProcess

class Hangs(LoopProcess):
    shutdown_limit = 0.5

    def __init__(self):
        self.loop = asyncio.new_event_loop()
        self.node = None

    def shutdown(self):
        time.sleep(3600)  # as a middleware that deadlocks in its clean-up

process = Hangs()
process.loop.call_later(0.05, lambda: os.kill(os.getpid(), signal.SIGTERM))
process.run_forever()
"""


def test_a_shutdown_that_hangs_ends_the_process_after_its_limit() -> None:
    import subprocess
    import sys

    from cyborg.middleware.loop_process import HUNG_EXIT

    run = subprocess.run(
        [sys.executable, "-c", HANGS], capture_output=True, text=True, timeout=30, check=False
    )
    assert run.returncode == HUNG_EXIT, run.stderr
    assert "did not finish within 0.5 s" in run.stderr
