"""From sound to what the robot understood: detector -> recogniser -> the robot's parser.

`Listener.push(frame)` takes 30 ms frames as they arrive (a file, a microphone);
when an utterance ends it returns what was heard: the transcript, the
recogniser's confidence and the parser's reading (`event`, `place`). The
vocabulary follows the places: `set_places` rebuilds the grammar when the names
change. While `gated` (the robot's speaker plays) frames are dropped and an
utterance in progress is thrown away, so the robot never answers itself.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from cyborg.modules.intents import Intent
from cyborg.modules.understanding import Heard, Understander, default_understander
from cyborg.navigation.understanding import NamedPlace
from cyborg.voice.audio import Samples, frames
from cyborg.voice.backends import Recogniser
from cyborg.voice.vad import Segmenter
from cyborg.voice.vocabulary import Vocabulary, build_vocabulary

log = logging.getLogger("cyborg.voice")


@dataclass(frozen=True, slots=True)
class Utterance:
    transcript: str
    confidence: float
    heard: Heard
    start: float
    """Stream seconds where the detector found speech."""
    end: float
    """Stream seconds where the speech ended."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "transcript": self.transcript,
            "confidence": round(self.confidence, 3),
            "event": self.heard.event,
            "place": self.heard.place,
            "intent": self.heard.intent,
            "start_s": round(self.start, 3),
            "end_s": round(self.end, 3),
        }


def _place_key(places: Iterable[str | NamedPlace]) -> tuple[tuple[str, ...], ...]:
    return tuple(sorted((p,) if isinstance(p, str) else (p.name, *p.aliases) for p in places))


class Listener:
    def __init__(
        self,
        recogniser: Recogniser,
        places: Iterable[str | NamedPlace] = (),
        *,
        understander: Understander | None = None,
        intents: Iterable[Intent] | None = None,
        segmenter: Segmenter | None = None,
    ) -> None:
        self.recogniser = recogniser
        self.understander = understander or default_understander()
        self.intents = list(self.understander.intents if intents is None else intents)
        self.segmenter = segmenter or Segmenter()
        self.places: list[str | NamedPlace] = []
        self._place_key: tuple[tuple[str, ...], ...] | None = None
        self.vocabulary: Vocabulary | None = None
        self._gated = False
        self._start = 0.0
        self.on_start: Callable[[], None] | None = None
        """Called when an utterance starts (barge-in)."""
        self.set_places(places)

    # -- vocabulary ------------------------------------------------------------
    def set_places(self, places: Iterable[str | NamedPlace]) -> bool:
        """Listen for `places` from the next utterance on; True when the grammar changed."""
        places = list(places)
        key = _place_key(places)
        if key == self._place_key:
            return False
        self.places, self._place_key = places, key
        vocabulary = build_vocabulary(self.intents, places, self.recogniser.known)
        if vocabulary.unknown_words and (
            self.vocabulary is None or vocabulary.unknown_words != self.vocabulary.unknown_words
        ):
            log.warning(
                "the recogniser's dictionary lacks %s: sentences with them are not heard",
                ", ".join(vocabulary.unknown_words),
            )
        self.vocabulary = vocabulary
        if self.segmenter.in_speech:
            self.segmenter.reset()
        self.recogniser.set_vocabulary(vocabulary)
        return True

    # -- the robot's own voice -------------------------------------------------
    @property
    def gated(self) -> bool:
        return self._gated

    def gate(self, closed: bool) -> None:
        """Stop (True) or resume (False) hearing; closing drops an utterance in progress."""
        if closed and not self._gated and self.segmenter.in_speech:
            self.recogniser.finish()  # what it heard so far is thrown away
        if closed:
            self.segmenter.reset()
        self._gated = closed

    # -- hearing ---------------------------------------------------------------
    def push(self, frame: Samples) -> list[Utterance]:
        """One 30 ms frame; the utterance it ends, if any."""
        if self._gated:
            self.segmenter.time += len(frame) / 16000
            return []
        out: list[Utterance] = []
        for event in self.segmenter.push(frame):
            if event.kind == "start":
                self._start = event.time
                if self.on_start is not None:
                    self.on_start()
                self.recogniser.start()
                self.recogniser.feed(event.audio)
            elif event.kind == "audio":
                self.recogniser.feed(event.audio)
            else:
                heard = self._finish(event.time)
                if heard is not None:
                    out.append(heard)
        return out

    def flush(self) -> list[Utterance]:
        """The stream ended: the utterance still open, if any."""
        if not self.segmenter.in_speech or self._gated:
            return []
        heard = self._finish(self.segmenter.end().time)
        return [] if heard is None else [heard]

    def _finish(self, end: float) -> Utterance | None:
        transcript = self.recogniser.finish()
        if transcript is None:
            return None
        heard = self.understander.parse(transcript.text, self.places)
        return Utterance(transcript.text, transcript.confidence, heard, self._start, end)

    def hear(self, samples: Samples) -> Iterator[Utterance]:
        """Every utterance in a recording."""
        for frame in frames(samples):
            yield from self.push(frame)
        yield from self.flush()
