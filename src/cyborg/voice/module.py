"""The speech recognition node (`cyborg_speech_recognition`): what it hears, on `/text_from_speech`.

It listens to a source (a microphone, a recording), finds utterances, recognises
them against the robot's vocabulary and publishes each transcript on
`/text_from_speech`, where the robot's modules read typed speech too. Every
`places_every` seconds it reads the navigation database's places and rebuilds
the vocabulary when they changed.

The robot does not hear itself: from the text-to-speech node's `speaking` until
its `spoken` or `cut` and `echo_tail` seconds after (the room's echo), sound is
dropped and an utterance in progress is thrown away.

Barge-in (`barge_in=True`, for a microphone the robot's voice does not reach: a headset,
an echo-cancelling array): the gate stays open, and a user who starts speaking while
the robot talks stops its current utterance (`/cyborg_text_to_speech/barge_in`).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from cyborg import names
from cyborg.errors import CyborgError
from cyborg.msgs.std_msgs import String
from cyborg.names import BARGE_IN, CUT, HEARD, SPEAKING, SPOKEN
from cyborg.navigation.understanding import NamedPlace
from cyborg.node.api import MessageInfo, Node
from cyborg.voice.audio import Samples
from cyborg.voice.backends import make_recogniser
from cyborg.voice.listener import Listener, Utterance
from cyborg.voice.sources import FileSource, MicrophoneSource, open_source

NODE_NAME = "cyborg_speech_recognition"
SOURCE_PARAM = f"/{NODE_NAME}/source"
"""Where the node listens when started without a source: 'microphone' or a WAV path."""


class SpeechRecognition:
    def __init__(
        self,
        node: Node,
        *,
        source: str | Path | None = None,
        places: Callable[[], Iterable[str | NamedPlace]] | None = None,
        recogniser: str = "pocketsphinx",
        model: str | Path | None = None,
        search: str = "lm",
        places_every: float = 2.0,
        echo_tail: float = 0.3,
        min_confidence: float = 0.0,
        barge_in: bool = False,
    ) -> None:
        self.node = node
        self.log = node.log
        self._places = places
        self.min_confidence = min_confidence
        self.echo_tail = echo_tail
        backend = make_recogniser(recogniser, Path(model) if model else None, search)
        self.listener = Listener(backend, self._read_places())
        self.heard: list[Utterance] = []
        self.dropped_while_speaking = 0
        self.finished = source is None
        self._speaking = 0
        self._reopen: Any = None
        self.barge_in = barge_in
        self._barge_in = node.publisher(BARGE_IN, String)
        self.listener.on_start = self._on_utterance_start
        self._text = node.publisher(names.TEXT_FROM_SPEECH, String)
        self._json = node.publisher(HEARD, String)
        node.subscribe(SPEAKING, String, self._on_speaking, queue_size=100)
        node.subscribe(SPOKEN, String, self._on_spoken, queue_size=100)
        node.subscribe(CUT, String, self._on_spoken, queue_size=100)
        if places is not None and places_every > 0:
            node.every(places_every, self._refresh_places)
        self.source: FileSource | MicrophoneSource | None = None
        if source is None:  # on ROS: `rosparam set /cyborg_speech_recognition/source microphone`
            source = node.get_param(SOURCE_PARAM, None) or None
            self.finished = source is None
        if source is not None:
            self.source = open_source(source)
            self.log.info("listening to %s with %s", self.source.description, backend.name)
            node.spawn(self._run_source(), name="hearing")

    # -- places ----------------------------------------------------------------
    def _read_places(self) -> list[str | NamedPlace]:
        if self._places is None:
            return []
        try:
            return list(self._places())
        except CyborgError as exc:
            self.log.warning("cannot read the places: %s", exc)
            return list(self.listener.places) if hasattr(self, "listener") else []

    def _refresh_places(self) -> None:
        if self.listener.set_places(self._read_places()):
            self.log.info("vocabulary rebuilt: %d places", len(self.listener.places))

    # -- the robot's own voice -------------------------------------------------
    def _on_speaking(self, msg: String, info: MessageInfo) -> None:
        self._speaking += 1
        if self.barge_in:
            return  # no echo reaches the microphone (a headset): the user may interrupt
        if self._reopen is not None:
            self._reopen.cancel()
            self._reopen = None
        self.listener.gate(True)

    def _on_spoken(self, msg: String, info: MessageInfo) -> None:
        self._speaking = max(0, self._speaking - 1)
        if self._speaking == 0 and self.listener.gated:
            if self._reopen is not None:
                self._reopen.cancel()
            self._reopen = self.node.call_later(self.echo_tail, self._open)

    def _open(self) -> None:
        self._reopen = None
        if self._speaking == 0:
            self.listener.gate(False)

    def _on_utterance_start(self) -> None:
        if self.barge_in and self._speaking > 0:
            self.log.info("the user speaks over the robot: its speech stops")
            self._barge_in.publish(String("barge_in"))

    # -- hearing ---------------------------------------------------------------
    def feed(self, frame: Samples) -> None:
        """One 30 ms frame of sound (sources call this; so may tests)."""
        if self.listener.gated:
            self.dropped_while_speaking += 1
        for utterance in self.listener.push(frame):
            self._publish(utterance)

    def _publish(self, utterance: Utterance) -> None:
        if utterance.confidence < self.min_confidence:
            self.log.info(
                "not sure enough of %r (%.2f)", utterance.transcript, utterance.confidence
            )
            return
        self.heard.append(utterance)
        self.log.info("heard %r", utterance.transcript)
        self._text.publish(String(utterance.transcript))
        self._json.publish(String(json.dumps(utterance.to_dict())))

    async def _run_source(self) -> None:
        assert self.source is not None
        try:
            await self.source.run(self.feed, self.node.sleep)
            for utterance in self.listener.flush():
                self._publish(utterance)
        except CyborgError as exc:
            self.log.error("%s", exc)
        finally:
            self.finished = True
