"""Saying a line through text-to-speech and waiting until it has been spoken.

Modules publish `std_msgs/String` on `/cyborg_text_to_speech/text_to_speech`
(through the speaker gatekeeper); the TTS node reports each utterance it
finishes on `/cyborg_text_to_speech/spoken`. `Speaker.say_and_wait` waits for
that report (bounded: a blocked or lost line must not hang a module).
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable

from cyborg.msgs.std_msgs import String
from cyborg.names import CUT, SPOKEN, TEXT_TO_SPEECH
from cyborg.node.api import MessageInfo, Node

SPEAKER = "speaker"
"""The resource a state names for the nodes that may speak (`resources: {speaker: ...}`)."""
SPEAKER_ALIASES = ("trollface",)
"""Other names of the speaker resource: the robot's original controller called it `trollface`."""

WORDS_PER_MINUTE = 160.0


def speaking_time(text: str, words_per_minute: float = WORDS_PER_MINUTE) -> float:
    """How long saying `text` takes: words at `words_per_minute` plus a short pause."""
    words = max(1, len(text.split()))
    return 0.3 + 60.0 * words / max(1.0, words_per_minute)


class Speaker:
    """A module's mouth: `say(text)` and `await say_and_wait(text)`."""

    def __init__(self, node: Node) -> None:
        self.node = node
        self._pub = node.publisher(TEXT_TO_SPEECH, String)
        self._waiting: dict[str, list[asyncio.Future[bool]]] = {}
        node.subscribe(SPOKEN, String, self._on_done(True))
        node.subscribe(CUT, String, self._on_done(False))

    def say(self, text: str) -> None:
        self.node.log.info("say %r", text)
        self._pub.publish(String(text))

    async def say_and_wait(self, text: str, timeout: float | None = None) -> bool:
        """Say `text`; True once it was spoken, False when cut or after `timeout` seconds."""
        limit = timeout if timeout is not None else 5.0 + 2.0 * speaking_time(text)
        future: asyncio.Future[bool] = self.node.loop.create_future()
        self._waiting.setdefault(text, []).append(future)
        self.say(text)
        try:
            return await asyncio.wait_for(asyncio.shield(future), limit)
        except TimeoutError:
            self.node.log.warning("%r was not reported spoken within %.1f s", text, limit)
            return False
        finally:
            waiters = self._waiting.get(text, [])
            if future in waiters:
                waiters.remove(future)
            if not waiters:
                self._waiting.pop(text, None)

    def _on_done(self, spoken: bool) -> Callable[[String, MessageInfo], None]:
        def callback(msg: String, info: MessageInfo) -> None:
            for future in self._waiting.get(msg.data, []):
                if not future.done():
                    future.set_result(spoken)
                    return

        return callback
