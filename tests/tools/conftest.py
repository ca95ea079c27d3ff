"""A live embedded system with the dashboard, run on its own thread as `cyborg demo` runs it.

Everything of the system (its SQLite connections included) is created and run on
that thread; tests talk to it over real sockets, and reach into it only through
`LiveSystem.call`, which runs a function on the system's loop.
"""

from __future__ import annotations

import asyncio
import shutil
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from cyborg import names
from cyborg.launch.config import SystemConfig
from cyborg.msgs.cyborg_controller import EmotionalFeedback
from cyborg.msgs.std_msgs import String
from cyborg.names import GO_TO
from tests.tools.demo_process import demo  # noqa: F401 (the fixture, for every module here)

COMMAND_TOPICS: tuple[tuple[str, type[Any]], ...] = (
    (names.REGISTER_EVENT, String),
    (names.TEXT_FROM_SPEECH, String),
    (names.SET_EMOTIONAL_STATE, String),
    (names.SET_EMOTIONAL_VALUES, EmotionalFeedback),
    (names.EMOTIONAL_CONTROLLER, String),
    (GO_TO, String),
)
ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


class LiveSystem:
    def __init__(
        self,
        home: Path,
        *,
        speed: float | None = 5.0,
        modules: list[str] | None = None,
        behaviour_path: Path | None = None,
        host: str = "127.0.0.1",
        token: str | None = None,
        limits: Any = None,
        simulated: bool = True,
    ) -> None:
        self.home = home
        self.simulated = simulated
        """False: the embedded system on the wall clock (as ROS without simulated time)."""
        self.limits = limits
        self.speed = speed
        self.modules = modules
        self.behaviour_path = behaviour_path
        self.host = host
        self.token = token
        self.received: list[tuple[str, Any, str]] = []
        """(topic, message, sender) of every command topic, seen by a probe node."""
        self.launcher: Any = None
        self.server: Any = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self._ready = threading.Event()
        self._stop: asyncio.Future[None] | None = None
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, daemon=True, name="live-system")

    def start(self) -> LiveSystem:
        self._thread.start()
        if not self._ready.wait(30):
            raise RuntimeError("the live system did not start")
        if self._error is not None:
            raise self._error
        return self

    def _run(self) -> None:
        from cyborg.launch.embedded import EmbeddedLauncher
        from cyborg.tools.dashboard import serve_embedded

        try:
            self.home.mkdir(parents=True, exist_ok=True)
            config = SystemConfig(home=self.home)
            self.launcher = EmbeddedLauncher(
                config, speed=self.speed, modules=self.modules, simulated=self.simulated
            )
            system = self.launcher.system
            self.loop = system.loop
            probe = system.node("test_probe")
            for topic, msg_type in COMMAND_TOPICS:
                probe.subscribe(topic, msg_type, self._recorder(topic))
            self.server = serve_embedded(
                self.launcher,
                self.host,
                0,
                token=self.token,
                behaviour_path=self.behaviour_path,
                limits=self.limits,
            )

            async def main() -> None:
                self._stop = asyncio.get_running_loop().create_future()
                await self.server.wait_started()
                self._ready.set()
                await self._stop
                await self.server.aclose()

            system.run(main())
        except BaseException as exc:
            self._error = exc
            self._ready.set()
        finally:
            if self.launcher is not None:
                self.launcher.shutdown()

    def _recorder(self, topic: str) -> Callable[[Any, Any], None]:
        def record(msg: Any, info: Any) -> None:
            self.received.append((topic, msg, info.sender))

        return record

    def call(self, fn: Callable[[], Any], timeout: float = 10.0) -> Any:
        """Run `fn()` on the system's loop and return its result."""
        assert self.loop is not None

        async def run() -> Any:
            return fn()

        return asyncio.run_coroutine_threadsafe(run(), self.loop).result(timeout)

    def published(self, topic: str) -> list[Any]:
        return [msg for t, msg, _ in list(self.received) if t == topic]

    @property
    def url(self) -> str:
        return str(self.server.url)

    @property
    def ws_url(self) -> str:
        """The websocket with its secret in the handshake (as `cyborg console` connects)."""
        return f"{self.server.ws_url}?token={self.server.secret}"

    @property
    def bare_ws_url(self) -> str:
        """The websocket without any credential."""
        return str(self.server.ws_url)

    def stop(self) -> None:
        if self.loop is not None and self._stop is not None and not self.loop.is_closed():
            self.loop.call_soon_threadsafe(
                lambda: self._stop.done() or self._stop.set_result(None)  # type: ignore[union-attr]
            )
        self._thread.join(15)


@pytest.fixture
def live_system(tmp_path: Path) -> Iterator[Callable[..., LiveSystem]]:
    started: list[LiveSystem] = []

    def make(**kwargs: Any) -> LiveSystem:
        system = LiveSystem(tmp_path / f"home{len(started)}", **kwargs).start()
        started.append(system)
        return system

    yield make
    for system in started:
        system.stop()


def wait_for(predicate: Callable[[], Any], timeout: float = 10.0, poll: float = 0.05) -> Any:
    """Poll `predicate` in real time until it is truthy; fail the test on timeout."""
    import time

    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            pytest.fail(f"timed out after {timeout} s waiting for {predicate}")
        time.sleep(poll)
