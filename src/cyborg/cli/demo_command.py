"""`cyborg demo`: the whole robot on simulated time, live in the terminal.

    cyborg demo [--speed N] [--script FILE] [--log FILE] [--seed N] [--dashboard]
                [--behaviour FILE] [--add FRAGMENT ...] [--plugin NODE=TARGET ...]

Interactive in a terminal (a typed line is speech, `/help` lists commands);
with `--script FILE` (or input from a pipe or a file) the lines are read in
order and the demo ends after the last one. `--log FILE` writes every record
(state changes, emotion changes, utterances, motivator decisions, base poses)
as JSON lines.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import logging
import os
import signal
import stat
import sys
from collections.abc import Callable, Coroutine, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from cyborg.cli.demo_input import HELP, apply_line
from cyborg.cli.demo_view import LiveView, describe_position
from cyborg.cli.demo_voice import add_voice_options, after_audio, voice_config
from cyborg.cli.output_files import HomeLock, in_use, open_log, shared_home_warning
from cyborg.cli.plugin_options import add_plugin_options, plugin_config
from cyborg.cli.record_log import RecordLog
from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.launch.plugins import parse_plugins
from cyborg.launch.recorder import Recorder
from cyborg.names import WANDERING

if TYPE_CHECKING:
    from cyborg.tools.dashboard import DashboardServer

EOF_MARK = None
LISTENING = frozenset({"idle", "music", "conversation", "navigation_talking"})
"""States in which any speech gets an answer. Elsewhere some lines are taken (a new place
or a question about the trip on the way, an answer during a question) and some are not:
the hint waits to see whether anything came of the line."""
HINT_WINDOW_S = 5.0
"""Simulated seconds in which a line said in a busy state must lead to something (a
transition, a spoken answer) for the demo not to say that the robot did not listen."""
REACTIONS = frozenset({"state", "say"})
"""Records that show a line was acted on (a dropped event is not)."""
SCRIPT_GAP = 0.5
"""Simulated seconds between two script lines (a person does not type instantly)."""
CONTROLLER_LOGGER = "cyborg.node.cyborg_controller"
AUDIO_ANSWER_WAIT = 30.0
"""Simulated seconds `--audio` without a script waits for the robot's answer after the
recording ended."""
"""The controller node's logger: its warnings reach the screen without -v."""


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "demo",
        help="run the whole robot on simulated time and talk to it",
        description="Start every module embedded on simulated time and show what the robot "
        "does. Type a sentence to say it to the robot; /help lists the commands.",
    )
    parser.add_argument(
        "--speed",
        type=float,
        default=None,
        help="simulated seconds per real second (default: 1 when interactive, "
        "as fast as possible with --script)",
    )
    parser.add_argument("--script", metavar="FILE", help="read the input lines from FILE")
    parser.add_argument("--log", metavar="FILE", help="write every record as JSON lines to FILE")
    parser.add_argument(
        "--force", action="store_true", help="let --log replace a file that is not an earlier log"
    )
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument(
        "--map",
        metavar="FILE",
        help="the map the robot drives on: ARNL .map or map_server .yaml (default: the"
        " shipped map)",
    )
    add_plugin_options(parser)
    add_voice_options(parser)
    parser.add_argument("--dashboard", action="store_true", help="also serve the web dashboard")
    parser.add_argument("--host", help="dashboard address (default 127.0.0.1; with --dashboard)")
    parser.add_argument("--port", type=int, help="dashboard port (default 8765; with --dashboard)")
    parser.add_argument(
        "--allow-origin",
        metavar="NAME",
        action="append",
        default=[],
        help="another name (host, host:port or origin) the dashboard may be reached by",
    )
    parser.set_defaults(func=run_demo)


def _check_speed(speed: float | None) -> None:
    if speed is not None and not (0 < speed <= 1000):
        raise CyborgError(f"--speed must be above 0 and at most 1000, got {speed:g}")


def _stdin_kind() -> str:
    """'tty', 'pipe', 'file' or 'none'."""
    try:
        fd = sys.stdin.fileno()
    except (AttributeError, ValueError, OSError):
        return "none"
    if os.isatty(fd):
        return "tty"
    try:
        mode = os.fstat(fd).st_mode
    except OSError:
        return "none"
    return "file" if stat.S_ISREG(mode) else "pipe"


def _read_script(path: str) -> list[str]:
    try:
        return Path(path).read_text(encoding="utf-8-sig").splitlines()  # a BOM is not speech
    except FileNotFoundError as exc:
        raise CyborgError(f"script {path} does not exist") from exc
    except (OSError, UnicodeDecodeError) as exc:
        raise CyborgError(f"cannot read script {path}: {exc}") from exc


class _ViewLogHandler(logging.Handler):
    """Module errors, and the controller's warnings (a state whose server is missing, a module
    abandoned, ...), as one line in the view: no tracebacks on the user's screen."""

    def __init__(self, view: LiveView) -> None:
        super().__init__(logging.WARNING)
        self.view = view

    def emit(self, record: logging.LogRecord) -> None:
        if record.levelno >= logging.ERROR:
            self.view.print(f"  (error in {record.name}: {record.getMessage()})")
        elif record.name == CONTROLLER_LOGGER:
            self.view.print(f"  (controller: {record.getMessage()})")


@contextlib.contextmanager
def _quiet_logging(view: LiveView, verbose: int) -> Iterator[None]:
    logger = logging.getLogger("cyborg")
    if verbose:
        yield
        return
    controller = logging.getLogger(CONTROLLER_LOGGER)
    old = (logger.level, logger.propagate, controller.level)
    handler = _ViewLogHandler(view)
    logger.addHandler(handler)
    logger.setLevel(logging.ERROR)
    controller.setLevel(logging.WARNING)
    logger.propagate = False
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(old[0])
        logger.propagate = old[1]
        controller.setLevel(old[2])


def _in_state(recorder: Recorder, state: str) -> Callable[[], bool]:
    return lambda: recorder.state == state


class DemoSession:
    def __init__(self, launcher: EmbeddedLauncher, view: LiveView, out: TextIO) -> None:
        self.launcher = launcher
        self.view = view
        self.out = out
        self.lines: asyncio.Queue[str | None] = asyncio.Queue()
        self.done = False
        emotion = launcher.modules.get("emotion")
        self.emotions: tuple[str, ...] = (
            tuple(emotion.config.names()) if emotion is not None else ("neutral",)
        )
        navigation = launcher.modules.get("navigation")
        try:
            self.places = navigation.places() if navigation is not None else []
        except CyborgError:
            self.places = []
        self.reactions = 0
        """Transitions and spoken lines so far: whether a line was acted on."""
        self._hints: set[asyncio.Task[None]] = set()
        launcher.recorder.listen(self._count_reaction)

    def _count_reaction(self, record: dict[str, Any]) -> None:
        if record.get("kind") in REACTIONS:
            self.reactions += 1

    def _hint_unless_acted_on(self, state: str, line: str) -> None:
        """After a line said in a busy state: the hint that the robot does not listen there,
        only if nothing came of the line (the joke's "yes", the follower's "stop" do)."""
        mark = self.reactions

        async def hint() -> None:
            acted = await self.launcher.user.wait_until(
                lambda: self.reactions > mark, HINT_WINDOW_S, 0.1
            )
            if not acted:
                self.view.print(
                    f"  (busy in {state}, nothing came of {line!r}: the robot answers anything "
                    "in idle, music and conversation; on the way it takes a new place, 'never "
                    "mind', questions about the trip and small talk; a place question is kept "
                    "for the conversation)"
                )

        task = asyncio.ensure_future(hint())
        self._hints.add(task)
        task.add_done_callback(self._hints.discard)

    def status(self) -> str:
        rec = self.launcher.recorder
        p, a, d = rec.pad
        clock = self.launcher.system.clock.datetime().strftime("%H:%M:%S")
        speed = self.launcher.system.loop
        rate = getattr(speed, "rate", None)
        pace = "max" if rate is None else f"{rate:g}x"
        return (
            f"{clock} {rec.state or '...'} | {rec.emotion} P{p:+.2f} A{a:+.2f} D{d:+.2f} | "
            f"{describe_position(rec.pose, self.places)} | {pace}"
        )

    async def consume(self, gap: float) -> None:
        """Apply input lines in order; `/wait` and `/until` hold the next line back."""
        launcher = self.launcher
        while True:
            line = await self.lines.get()
            if line is EOF_MARK:
                return
            if line.strip().startswith("/") and not self.view.tty:
                self.view.print(f"> {line.strip()}")
            state = launcher.recorder.state
            spoken = line.strip() and not line.strip().startswith(("/", "#"))
            wandering = launcher.system.params.get(WANDERING, False)
            if spoken and state and state not in LISTENING and not wandering:
                self._hint_unless_acted_on(state, line.strip())
            action = apply_line(line, launcher, self.emotions)
            if self.view.tty and (action.wait or action.until_state):
                what = f"until {action.until_state}" if action.until_state else ""
                self.view.print(
                    f"  (waiting {what} up to {action.wait:g} s: lines you type wait too)"
                )
            if action.message:
                for text in action.message.splitlines():
                    self.view.print(text)
            if action.quit:
                return
            if action.until_state is not None:
                wanted = action.until_state
                recorder = launcher.recorder
                await launcher.user.wait_until(_in_state(recorder, wanted), action.wait, 0.1)
                if recorder.state != wanted:
                    self.view.print(f"  (still not in {wanted} after {action.wait:g} s)")
            elif action.wait:
                await asyncio.sleep(action.wait)
            elif line.strip() and gap:
                await asyncio.sleep(gap)

    # -- input sources ---------------------------------------------------------
    def feed(self, lines: list[str]) -> None:
        for line in lines:
            self.lines.put_nowait(line)
        self.lines.put_nowait(EOF_MARK)

    def read_pipe(self, fd: int) -> None:
        loop = self.launcher.system.loop
        buffer = b""

        def readable() -> None:
            nonlocal buffer
            try:
                chunk = os.read(fd, 4096)
            except OSError:
                chunk = b""
            if not chunk:
                loop.remove_reader(fd)
                if buffer:
                    self.lines.put_nowait(buffer.decode("utf-8", "replace"))
                self.lines.put_nowait(EOF_MARK)
                return
            buffer += chunk
            *complete, buffer = buffer.split(b"\n")
            for raw in complete:
                self.lines.put_nowait(raw.decode("utf-8", "replace"))

        try:
            loop.add_reader(fd, readable)
        except OSError:  # not pollable (e.g. /dev/null): read it at once
            self.feed(sys.stdin.read().splitlines())

    def read_keys(self, fd: int) -> None:
        """Characters from a terminal in cbreak mode, echoed on the status line."""
        loop = self.launcher.system.loop
        view = self.view
        escape = False

        def readable() -> None:
            nonlocal escape
            try:
                chunk = os.read(fd, 1024).decode("utf-8", "replace")
            except OSError:
                chunk = "\x04"
            for char in chunk:
                if escape:  # skip an escape sequence (arrow keys ...)
                    if char.isalpha() or char == "~":
                        escape = False
                    continue
                if char == "\x1b":
                    escape = True
                elif char in "\r\n":
                    line, view.typed = view.typed, ""
                    if line.strip().startswith("/"):
                        view.print(f"> {line.strip()}")
                    self.lines.put_nowait(line)
                elif char in "\x7f\b":
                    view.typed = view.typed[:-1]
                elif char == "\x15":
                    view.typed = ""
                elif char == "\x04":
                    if not view.typed:
                        self.lines.put_nowait(EOF_MARK)
                elif char.isprintable():
                    view.typed += char
            view.draw_status()

        loop.add_reader(fd, readable)


def _open_log(args: argparse.Namespace) -> RecordLog | None:
    path, script = args.log, args.script
    if path is None:
        return None
    if script is not None and _same_file(path, script):
        raise CyborgError(f"--log {path} is the script: writing the log would overwrite it")
    behaviour = Path(args.behaviour) if getattr(args, "behaviour", None) else None
    protected = in_use(home_dir(), behaviour, [*getattr(args, "add", []), script])
    return open_log(path, force=getattr(args, "force", False), protected=protected)


def _same_file(a: str, b: str) -> bool:
    try:
        return Path(a).resolve() == Path(b).resolve() or Path(a).samefile(b)
    except OSError:
        return False


def _start_dashboard(
    launcher: EmbeddedLauncher, host: str, port: int, view: LiveView, allow: tuple[str, ...] = ()
) -> DashboardServer | None:
    try:
        from cyborg.tools.dashboard import serve_embedded
        from cyborg.tools.token_source import given_token
    except ImportError:
        view.print("cyborg demo: the dashboard is not available in this installation")
        return None
    logging.getLogger("uvicorn.error").setLevel(logging.CRITICAL)  # we report failures ourselves
    try:
        server = serve_embedded(launcher, host, port, token=given_token(None), allow_origins=allow)
    except Exception as exc:  # a busy port must not stop the demo
        view.print(f"cyborg demo: the dashboard could not start: {exc}")
        return None

    async def announce() -> None:
        try:
            await server.wait_started()
        except Exception as exc:  # e.g. the port is taken: the demo goes on without it
            view.print(f"cyborg demo: the dashboard could not start: {exc}")
            return
        view.print(f"dashboard: {server.url}")  # with its token when not on loopback
        from cyborg.launch import run_file  # `cyborg console` finds the dashboard by it

        run_file.write(run_file.DASHBOARD, {"ws_url": server.ws_url, "token": server.token})

    launcher.system.loop.create_task(announce())
    return server


def run_interruptible(loop: asyncio.AbstractEventLoop, coro: Coroutine[Any, Any, None]) -> None:
    """Run `coro` on `loop`; Ctrl+C cancels it and then raises KeyboardInterrupt here.

    Python's own SIGINT handler raises KeyboardInterrupt in whatever code runs at that
    instant, often a dashboard connection's task, which uvicorn then reports as an
    'Exception in ASGI application' with a traceback; cancelling the demo's input task
    instead leaves every task intact for an orderly shutdown."""
    task = loop.create_task(coro)
    interrupted = False

    def interrupt() -> None:
        nonlocal interrupted
        interrupted = True
        task.cancel()

    try:
        loop.add_signal_handler(signal.SIGINT, interrupt)
    except (NotImplementedError, RuntimeError, ValueError):  # not the main thread, not Unix
        loop.run_until_complete(task)
        return
    try:
        loop.run_until_complete(task)
    except asyncio.CancelledError:
        if not interrupted:
            raise
    finally:
        loop.remove_signal_handler(signal.SIGINT)
    if interrupted:
        raise KeyboardInterrupt


def stop_dashboard(launcher: Any, server: DashboardServer | None) -> None:
    """Close the dashboard's connections before the system stops: a websocket handler that
    the shutdown cancels instead would end in uvicorn's 'Exception in ASGI application'."""
    if server is None or not server.started:
        return
    from cyborg.launch import run_file

    run_file.remove(run_file.DASHBOARD)
    with contextlib.suppress(Exception, KeyboardInterrupt):
        launcher.system.run(server.aclose())


def run_demo(args: argparse.Namespace) -> int:
    _check_speed(args.speed)
    if not args.dashboard and (args.host is not None or args.port is not None):
        raise CyborgError("--host and --port are for the dashboard: add --dashboard")
    if not args.dashboard and getattr(args, "allow_origin", None):
        raise CyborgError("--allow-origin is for the dashboard: add --dashboard")
    map_path = None
    if getattr(args, "map", None):
        from cyborg.maps.map_files import checked_map_path

        map_path = checked_map_path(args.map)  # a bad map: one line, before anything starts
    kind = _stdin_kind()
    script = _read_script(args.script) if args.script else None
    if script is None and kind == "file":
        script = sys.stdin.read().splitlines()
    interactive = script is None and kind == "tty"
    speed = args.speed if args.speed is not None else (None if script is not None else 1.0)
    out = sys.stdout
    tty_out = interactive and out.isatty()
    log = _open_log(args)
    view = LiveView(out, interactive_tty=tty_out)
    launcher: EmbeddedLauncher | None = None
    home_lock: HomeLock | None = None
    dashboard: DashboardServer | None = None
    saved_tty: Any = None
    verbose = getattr(args, "verbose", 0)
    with _quiet_logging(view, verbose):
        try:
            config = plugin_config(args, SystemConfig(home=home_dir(), seed=args.seed))
            if map_path is not None:
                config.map_path = map_path
            modules = voice_config(args, config, view.print)
            home_lock = HomeLock(config.home)
            if not home_lock.acquire():
                view.print(shared_home_warning(config.home))
            launcher = EmbeddedLauncher(
                config, speed=speed, plugins=parse_plugins(args.plugin), modules=modules
            )
            session = DemoSession(launcher, view, out)
            view.status = session.status
            recorder = launcher.recorder
            if log is not None:
                log.warn = view.print  # a full disk: one line in the view, the demo goes on
                recorder.listen(log.write)
            recorder.listen(view.on_record)
            clock = launcher.system.clock
            launcher.user.every(
                0.25, lambda: view.tick(recorder.elapsed(), clock.datetime().strftime("%H:%M:%S"))
            )
            if interactive:
                view.print("cyborg demo: the robot is starting. Type /help for commands.")
            if args.dashboard:
                dashboard = _start_dashboard(
                    launcher,
                    args.host or "127.0.0.1",
                    8765 if args.port is None else args.port,
                    view,
                    tuple(getattr(args, "allow_origin", ())),
                )
            if script is not None:
                session.feed(script)
            elif args.audio and kind != "tty":
                session.feed([f"/wait {AUDIO_ANSWER_WAIT:g}"])
            elif kind == "tty":
                fd = sys.stdin.fileno()
                saved_tty = _cbreak(fd)
                session.read_keys(fd)
            elif kind == "pipe":
                session.read_pipe(sys.stdin.fileno())
            else:
                session.feed([])
            gap = SCRIPT_GAP if not interactive else 0.0
            consume = session.consume(gap)
            if args.audio and not interactive:
                consume = after_audio(launcher, consume)
            run_interruptible(launcher.system.loop, consume)
            launcher.run_for(0.5)
            view.tick(recorder.elapsed() + 3600, clock.datetime().strftime("%H:%M:%S"))
            view.close()
            summary = (
                f"demo ended after {recorder.elapsed():.0f} s of simulated time: "
                f"{len(recorder.transitions)} state changes, {len(recorder.utterances)} "
                f"utterances"
            )
            if log is not None:
                summary += f"; log in {args.log}"
                if log.stopped is not None:
                    summary += f" (stopped after {log.records} records: {log.stopped})"
            if view.tty:
                out.write(summary + "\n")
            else:
                view.print(summary)  # a closed pipe is no error
        except KeyboardInterrupt:
            view.close()
            raise
        finally:
            if saved_tty is not None:
                _restore(sys.stdin.fileno(), saved_tty)
            if launcher is not None:
                if not verbose:  # a module's complaint while stopping is no news to the user
                    logging.getLogger("cyborg").setLevel(logging.CRITICAL)
                stop_dashboard(launcher, dashboard)
                with contextlib.suppress(Exception):
                    launcher.shutdown()
            if log is not None:
                log.close()
            if home_lock is not None:
                home_lock.release()
    return 0


def _cbreak(fd: int) -> Any:
    try:
        import termios
        import tty

        saved = termios.tcgetattr(fd)
        tty.setcbreak(fd)
        return saved
    except (ImportError, OSError):
        return None


def _restore(fd: int, saved: Any) -> None:
    with contextlib.suppress(Exception):
        import termios

        termios.tcsetattr(fd, termios.TCSADRAIN, saved)


__all__ = ["HELP", "register", "run_demo"]
