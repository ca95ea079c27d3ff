"""A recorded scenario C (the real embedded run, 2 s) and a replay server on its own thread."""

from __future__ import annotations

import asyncio
import json
import threading
from pathlib import Path
from typing import Any

from cyborg.scenarios.runner import run_scenario


def record_scenario(path: Path, name: str = "C") -> Path:
    with path.open("w", encoding="utf-8") as out:
        result = run_scenario(name, record=lambda r: out.write(json.dumps(r) + "\n"))
    assert result.passed, f"scenario {name} itself failed"
    return path


class ReplayThread:
    """`cyborg replay` as the CLI runs it (its own asyncio loop), on a thread."""

    def __init__(self, log: Path) -> None:
        from cyborg.tools.replay.server import load_replay

        self.source = load_replay(log)
        self.server: Any = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, daemon=True, name="replay")

    def start(self) -> ReplayThread:
        self._thread.start()
        if not self._ready.wait(20):
            raise RuntimeError("the replay server did not start")
        if self._error is not None:
            raise self._error
        return self

    def _run(self) -> None:
        from cyborg.tools.replay.server import replay_server

        loop = self.loop = asyncio.new_event_loop()
        try:
            self.server = replay_server(self.source, loop, "127.0.0.1", 0)

            async def main() -> None:
                await self.server.wait_started()
                self._ready.set()
                await self.server.task

            loop.run_until_complete(main())
        except BaseException as exc:
            self._error = exc
            self._ready.set()
        finally:
            loop.close()

    @property
    def url(self) -> str:
        return str(self.server.url)

    def stop(self) -> None:
        if self.loop is not None and not self.loop.is_closed():
            self.loop.call_soon_threadsafe(self.server.stop)
        self._thread.join(10)
