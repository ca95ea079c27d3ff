"""The text-to-speech output node (`cyborg_text_to_speech`): a queue of utterances.

It speaks what the speaker gatekeeper forwards (`/cyborg_text_to_speech/speak`),
one utterance at a time, announcing each on `.../speaking` when it starts and
on `.../spoken` when it is done, so modules can wait for their line.

Who asked: the gatekeeper's forwarded message no longer carries its sender, so
the node also listens to the gatekeeper's input (`.../text_to_speech`) and
matches each forwarded text to the oldest request with the same text from a
node the `speaker` resource allows. If no request matches (a message reordered
on a real network), the utterance belongs to every node the resource allowed
when it arrived.

Cutting: when a transition happens on an event other than `succeeded` /
`aborted`, the state just left allowed the utterance's owner to speak (so the
owner was preempted) and the new state's `speaker` resource no longer does,
the current utterance stops at once and its queued ones are dropped; each is
announced on `.../cut`. A module that ends by itself (`succeeded`) is not cut:
its last words are finished. A transition on `stop` (the user said "stop" or
"be quiet") cuts everything, whoever owns it: the robot falls silent before it
says that it stopped.

Barge-in: a visitor who speaks over the robot (`.../barge_in` from the voice, or a
line heard on `/text_from_speech`, typed or recognised) cuts the sentence being
said; what is queued goes on. The visitor's line is answered by whoever listens.
"""

from __future__ import annotations

import asyncio
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cyborg import names
from cyborg.gatekeeper import allowed_nodes
from cyborg.modules.speech import SPEAKER, SPEAKER_ALIASES, WORDS_PER_MINUTE
from cyborg.modules.stop import STOP_EVENT
from cyborg.modules.voices import Voice, choose_voice
from cyborg.msgs.cyborg_controller import Transition
from cyborg.msgs.std_msgs import String
from cyborg.names import BARGE_IN, CUT, SPEAK, SPEAKING, SPOKEN, TEXT_TO_SPEECH
from cyborg.node.api import MessageInfo, Node
from cyborg.node.names import base_name

RESOURCE = SPEAKER
OUTCOMES = frozenset({"succeeded", "succeded", "aborted"})


@dataclass(slots=True)
class Utterance:
    text: str
    owners: frozenset[str]
    queued_at: float


class TextToSpeech:
    def __init__(
        self,
        node: Node,
        home: Path,
        *,
        voice: str = "auto",
        words_per_minute: float = WORDS_PER_MINUTE,
        max_queue: int = 50,
        max_chars: int = 500,
    ) -> None:
        self.node = node
        self.voice: Voice = choose_voice(node, voice, words_per_minute, home)
        self.max_chars = max_chars
        self.queue: deque[Utterance] = deque(maxlen=max_queue)
        self.current: Utterance | None = None
        self.spoken: deque[str] = deque(maxlen=200)
        self.cut_count = 0
        self._requests: deque[tuple[str, str]] = deque(maxlen=200)
        self._state_allowed: frozenset[str] = frozenset()
        self._wakeup = asyncio.Event()
        self._speaking_task: asyncio.Task[None] | None = None
        self._speaking_pub = node.publisher(SPEAKING, String)
        self._spoken_pub = node.publisher(SPOKEN, String)
        self._cut_pub = node.publisher(CUT, String)
        node.subscribe(TEXT_TO_SPEECH, String, self._on_request, queue_size=1000)
        node.subscribe(SPEAK, String, self._on_speak, queue_size=1000)
        node.subscribe(names.TRANSITION, Transition, self._on_transition)
        node.subscribe(BARGE_IN, String, self._on_barge_in)
        node.subscribe(names.TEXT_FROM_SPEECH, String, self._on_heard)
        node.log.info("text to speech: %s", self.voice.description)
        self._worker = node.spawn(self._work(), name="tts")

    # -- inputs ----------------------------------------------------------------
    def _allowed(self) -> frozenset[str]:
        resources: Any = self.node.get_param(names.STATE_RESOURCES, {})
        return allowed_nodes(resources, (RESOURCE, *SPEAKER_ALIASES))

    def _on_request(self, msg: String, info: MessageInfo) -> None:
        self._requests.append((msg.data, base_name(info.sender)))

    def _on_speak(self, msg: String, info: MessageInfo) -> None:
        text = " ".join(msg.data.split())[: self.max_chars]
        if not text:
            return
        allowed = self._allowed()
        owners = allowed
        for index, (asked, sender) in enumerate(self._requests):
            if asked == msg.data and (sender in allowed or not allowed):
                owners = frozenset({sender})
                del self._requests[index]
                break
        if len(self.queue) == self.queue.maxlen:
            dropped = self.queue.popleft()
            self.node.log.warning("speech queue full: dropped %r", dropped.text)
            self._cut_pub.publish(String(dropped.text))
        self.queue.append(Utterance(text, owners, self.node.now()))
        self._wakeup.set()

    def _on_transition(self, msg: Transition, info: MessageInfo) -> None:
        before, allowed = self._state_allowed, self._allowed()
        self._state_allowed = allowed
        if msg.event in OUTCOMES or not msg.event:
            return

        silence = msg.event == STOP_EVENT

        def preempted(utterance: Utterance) -> bool:
            if silence:  # all that was asked before the stop (not what is said about it)
                return not msg.stamp or utterance.queued_at <= msg.stamp
            # its owner spoke in the state just left and may not speak in the new one
            return bool(utterance.owners & before) and not (utterance.owners & allowed)

        kept: deque[Utterance] = deque(maxlen=self.queue.maxlen)
        for utterance in self.queue:
            if not preempted(utterance):
                kept.append(utterance)
            else:
                self._cut(utterance, "dropped")
        self.queue = kept
        current = self.current
        if current is not None and preempted(current):
            task = self._speaking_task
            if task is not None and not task.done():
                task.cancel()
            self._cut(current, "cut off")
            self.current = None

    def _on_heard(self, msg: String, info: MessageInfo) -> None:
        """A visitor's line (typed, or recognised after they spoke over the robot) cuts
        the sentence being said: the robot's answer to it must not wait behind old words."""
        if msg.data.strip():
            self._on_barge_in(msg, info)

    def _on_barge_in(self, msg: String, info: MessageInfo) -> None:
        """A user speaks over the robot: the current utterance stops (the queue goes on)."""
        current = self.current
        if current is None:
            return
        task = self._speaking_task
        if task is not None and not task.done():
            task.cancel()
        self._cut(current, "cut off by the user's voice:")
        self.current = None

    def _cut(self, utterance: Utterance, how: str) -> None:
        self.cut_count += 1
        self.node.log.info("%s %r (%s preempted)", how, utterance.text, ", ".join(utterance.owners))
        self._cut_pub.publish(String(utterance.text))

    # -- speaking --------------------------------------------------------------
    async def _work(self) -> None:
        while True:
            while not self.queue:
                self._wakeup.clear()
                await self._wakeup.wait()
            utterance = self.queue.popleft()
            self.current = utterance
            self._speaking_pub.publish(String(utterance.text))
            self._speaking_task = self.node.spawn(self.voice.speak(utterance.text), name="speak")
            try:
                await asyncio.shield(self._speaking_task)
            except asyncio.CancelledError:
                if self._speaking_task.cancelled() and self.current is not utterance:
                    continue  # cut: the next one
                raise
            except Exception as exc:  # a voice that failed must not stop the queue
                self.node.log.error("speaking %r failed: %r", utterance.text, exc)
            if self.current is utterance:
                self.current = None
                self.spoken.append(utterance.text)
                self._spoken_pub.publish(String(utterance.text))
