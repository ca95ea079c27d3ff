"""A dropped event comes back where it was sent: a second reply to the command that sent it.

The command's own reply ("sent event X") only says the event was published: the
controller decides later, on its loop. When it drops the event, the bridge emits
a `drop` item (`cyborg.tools.bridge`); the websocket connection that sent that
event then gets another reply with the same request id, `ok: false`, `dropped:
true` and the controller's reason, which the page's reply box and the console's
bottom line show instead of the earlier "sent". Only the connection that sent
the event is told (another operator's page sees the drop in the event log, as
every drop), and only about the bridge's own events (a module's dropped event is
not an answer to anybody's command).
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import Awaitable, Callable
from typing import Any

from cyborg.tools.dashboard.hub import to_json
from cyborg.tools.dashboard.source import Item

MAX_PENDING = 64
"""Events a connection waits on at once (older ones are forgotten: a flood is no reason
to keep an unbounded table)."""


class DropReplies:
    """Per websocket connection: the events it sent that the controller has not taken yet."""

    def __init__(self, send: Callable[[str], Awaitable[None]]) -> None:
        self._send = send
        self.lock = asyncio.Lock()
        """Held while a reply is written, so a drop's reply never overtakes the 'sent' one."""
        self._pending: dict[str, Any] = {}
        self._tasks: set[asyncio.Task[None]] = set()

    def expect(self, text: str, reply: dict[str, Any] | None) -> None:
        """After a command: wait for a drop of the event it sent, if it sent one."""
        if reply is None or not reply.get("ok"):
            return
        try:
            data = json.loads(text)
        except ValueError:
            return
        if isinstance(data, dict) and data.get("cmd") == "event":
            name = str(data.get("name", "")).strip()
            self._pending.pop(name, None)
            self._pending[name] = reply.get("id")
            while len(self._pending) > MAX_PENDING:
                self._pending.pop(next(iter(self._pending)))

    def on_items(self, items: list[Item]) -> None:
        """The bridge's changes: answer a drop of an awaited event, forget a taken one."""
        for kind, data in items:
            if not isinstance(data, dict):
                continue
            name = data.get("event")
            if kind == "transition" and name in self._pending:
                del self._pending[name]  # taken: the 'sent' reply stands
            elif kind == "drop" and data.get("own") and name in self._pending:
                request_id = self._pending.pop(name)
                reply = {
                    "type": "reply",
                    "id": request_id,
                    "ok": False,
                    "dropped": True,
                    "error": f"dropped: {data.get('reason', '')}",
                }
                task = asyncio.ensure_future(self._reply(reply))
                self._tasks.add(task)
                task.add_done_callback(self._tasks.discard)

    async def _reply(self, reply: dict[str, Any]) -> None:
        async with self.lock:
            try:
                await self._send(to_json(reply))
            except Exception:  # the connection closed meanwhile: nobody to tell
                return

    def close(self) -> None:
        for task in list(self._tasks):
            task.cancel()
