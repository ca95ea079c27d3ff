"""The console: a textual app attached to a running system through the bridge's websocket.

It reconnects by itself when the connection drops (the system restarts, the
network blips), showing the state of the link in the header line.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import time
import urllib.error
import urllib.request
from typing import Any
from urllib.parse import urlsplit, urlunsplit

import websockets
from textual.app import App, ComposeResult
from textual.containers import Horizontal, Vertical
from textual.css.query import NoMatches
from textual.widgets import Button, Footer, Input, Label, RichLog, Static

from cyborg.terminal import safe
from cyborg.tools.console.model import ConsoleModel, parse_pad
from cyborg.tools.token_source import TOKEN_ENV

FIELDS = (
    ("previous", "Previous state"),
    ("event", "Event"),
    ("current", "Current state"),
    ("emotion", "Current emotion"),
    ("pad", "PAD"),
    ("emotions", "Emotions"),
)


def fetch_secret(ws_url: str, timeout: float = 5.0) -> str:
    """The secret a dashboard without a token wants on its websocket: `GET /api/session`
    on the same host and port (only a client that can reach it directly gets it)."""
    parts = urlsplit(ws_url)
    scheme = "https" if parts.scheme == "wss" else "http"
    url = urlunsplit((scheme, parts.netloc, "/api/session", "", ""))
    try:
        with urllib.request.urlopen(url, timeout=timeout) as response:
            secret = json.loads(response.read(4096)).get("secret")
    except urllib.error.HTTPError as exc:
        raise ConnectionError(
            f"the dashboard refused the console ({exc.code}): set {TOKEN_ENV} to its token"
        ) from exc
    except AttributeError as exc:
        raise ValueError("the dashboard's session answer is not an object") from exc
    if not isinstance(secret, str):
        raise ValueError("the dashboard sent no session secret")
    return secret


def _clock(t: Any) -> str:
    try:
        return time.strftime("%H:%M:%S", time.localtime(float(t)))
    except (TypeError, ValueError, OverflowError):
        return "--:--:--"


def _line(entry: dict[str, Any]) -> str:
    """`TIME KIND: TEXT`; a text that already begins with its kind (the bridge's `dropped:
    REASON`, as the page shows it) is not prefixed twice."""
    kind, text = str(entry.get("kind", "")), str(entry.get("text", ""))
    if not text.startswith(f"{kind}:"):
        text = f"{kind}: {text}"
    return safe(f"{_clock(entry.get('t'))} {text}")


class ConsoleApp(App[None]):
    TITLE = "cyborg console"
    CSS = """
    #fields { height: auto; border: round $accent; padding: 0 1; }
    .field { height: 1; }
    .name { width: 18; color: $text-muted; }
    .value { width: 1fr; text-style: bold; }
    #logs { height: 1fr; }
    #event-log, #utterances { width: 1fr; border: round $primary; }
    #controls { height: auto; }
    #controls Horizontal { height: auto; }
    #controls Input { width: 1fr; }
    #status { height: 1; }
    #reply { height: 1; color: $warning; }
    """
    BINDINGS = [("ctrl+q", "quit", "Quit")]

    def __init__(self, url: str, token: str | None = None) -> None:
        super().__init__()
        self.url = url
        self.token = token
        self.model = ConsoleModel()
        self._ws: Any = None
        self._next_id = 0
        self.malformed = 0
        self.connected = asyncio.Event()

    def compose(self) -> ComposeResult:
        yield Static("connecting...", id="status")
        with Vertical(id="fields"):
            for key, title in FIELDS:
                with Horizontal(classes="field"):
                    yield Label(title, classes="name")
                    yield Label("-", id=f"f-{key}", classes="value")
        with Horizontal(id="logs"):
            yield RichLog(id="event-log", markup=False, wrap=True, max_lines=500, min_width=20)
            yield RichLog(id="utterances", markup=False, wrap=True, max_lines=500, min_width=20)
        with Vertical(id="controls"):
            with Horizontal():
                yield Input(placeholder="event (Enter sends)", id="event")
                yield Input(placeholder="speech text", id="speech")
            with Horizontal():
                yield Input(placeholder="emotion name", id="emotion")
                yield Input(placeholder="PAD: P A D", id="pad")
                yield Button("Emotions on", id="on")
                yield Button("Emotions off", id="off")
        yield Static("", id="reply")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#event-log", RichLog).border_title = "Event log"
        self.query_one("#utterances", RichLog).border_title = "Utterances"
        self.query_one("#event", Input).focus()
        self.run_worker(self._connection(), exclusive=True, name="connection")

    # -- the link -------------------------------------------------------------
    async def _connection(self) -> None:
        backoff = 0.25
        while True:
            try:
                secret = self.token or await asyncio.to_thread(fetch_secret, self.url)
                async with websockets.connect(
                    self.url,
                    max_size=2**26,
                    additional_headers={"Authorization": f"Bearer {secret}"},
                ) as ws:
                    self._ws = ws
                    backoff = 0.25
                    self._status("connected to " + self.url.split("?")[0])
                    self.connected.set()
                    async for raw in ws:
                        self._take(raw)
            except asyncio.CancelledError:
                raise
            except (OSError, websockets.WebSocketException, ValueError) as exc:
                self._status(f"no connection to {self.url.split('?')[0]} ({exc}); retrying...")
            finally:
                self._ws = None
                self.connected.clear()
            await asyncio.sleep(backoff)
            backoff = min(backoff * 2, 5.0)

    def _status(self, text: str) -> None:
        # the link's worker may report while the app is closing and its widgets are gone
        with contextlib.suppress(NoMatches):
            self.query_one("#status", Static).update(safe(text))

    def _take(self, raw: str | bytes) -> None:
        """One server message; a malformed one is counted and skipped, never fatal."""
        try:
            message = json.loads(raw)
            if not isinstance(message, dict):
                raise ValueError("not an object")
            self._receive(message)
        except (ValueError, TypeError, KeyError, IndexError, AttributeError):
            self.malformed += 1
            self.query_one("#reply", Static).update(
                f"ignored {self.malformed} malformed message(s) from the server"
            )

    def _receive(self, message: dict[str, Any]) -> None:
        if message.get("type") == "reply":
            if message.get("ok"):
                text = message.get("done")
            elif message.get("dropped"):  # sent, and the controller dropped it: its reason
                text = message.get("error")
            else:
                text = f"refused: {message.get('error')}"
            self.query_one("#reply", Static).update(safe(text))
            return
        changes = self.model.apply(message)
        if changes.fields:
            self._show_fields()
        if changes.reset:
            self._refill_logs()
        for entry in changes.log:
            self._write_log(entry)
        for entry in changes.utterances:
            self._write_utterance(entry)

    def _show_fields(self) -> None:
        m = self.model
        values = {
            "previous": m.previous or "-",
            "event": m.event or "-",
            "current": m.current or "-",
            "emotion": m.emotion or "-",
            "pad": "({:+.2f}, {:+.2f}, {:+.2f})".format(*m.pad),
            "emotions": {None: "?", True: "on", False: "off"}[m.emotions_enabled],
        }
        for key, value in values.items():
            self.query_one(f"#f-{key}", Label).update(safe(value))

    def _refill_logs(self) -> None:
        self.query_one("#event-log", RichLog).clear()
        self.query_one("#utterances", RichLog).clear()
        for entry in self.model.log:
            self._write_log(entry)
        for entry in self.model.utterances:
            self._write_utterance(entry)

    def _write_log(self, entry: dict[str, Any]) -> None:
        self.query_one("#event-log", RichLog).write(_line(entry))

    def _write_utterance(self, entry: dict[str, Any]) -> None:
        self.query_one("#utterances", RichLog).write(_line(entry))

    # -- controls -------------------------------------------------------------
    async def send(self, command: dict[str, Any]) -> None:
        if self._ws is None:
            self.query_one("#reply", Static).update("not connected: command not sent")
            return
        self._next_id += 1
        with contextlib.suppress(websockets.WebSocketException):
            await self._ws.send(json.dumps({**command, "id": self._next_id}))

    async def on_input_submitted(self, event: Input.Submitted) -> None:
        value = event.value.strip()
        if not value:
            return
        field = event.input.id
        if field == "event":
            await self.send({"cmd": "event", "name": value})
        elif field == "speech":
            await self.send({"cmd": "speech", "text": value})
        elif field == "emotion":
            await self.send({"cmd": "emotion", "name": value})
        elif field == "pad":
            try:
                await self.send(parse_pad(value))
            except ValueError as exc:
                self.query_one("#reply", Static).update(str(exc))
                return
        event.input.value = ""

    async def on_button_pressed(self, event: Button.Pressed) -> None:
        if event.button.id in ("on", "off"):
            await self.send({"cmd": "emotions", "on": event.button.id == "on"})
