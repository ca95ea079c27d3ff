"""Voice activity detection: where an utterance starts and ends in a stream of frames.

Each 30 ms frame is classified by WebRTC's detector (shipped inside pocketsphinx);
an utterance starts when `start_frames` of the last `start_window` frames are speech
(a click or a cough is not one), and ends after `end_silence` seconds without speech.
The frames just before the start (`pre_roll`) are kept: the detector is a little
late, and the recogniser needs the first phone. An utterance longer than
`max_seconds` is ended there (a noise that never stops must not hold the decoder).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Literal

from cyborg.voice.audio import FRAME_SAMPLES, RATE, Samples

FRAME_SECONDS = FRAME_SAMPLES / RATE

Kind = Literal["start", "audio", "end"]


@dataclass(frozen=True, slots=True)
class SegmentEvent:
    kind: Kind
    """'start' (with the pre-roll), 'audio' (a frame inside the utterance), 'end'."""
    audio: bytes
    time: float
    """Stream seconds: of the frame's end; for 'end', of the last speech frame's end."""


class Segmenter:
    def __init__(
        self,
        *,
        aggressiveness: int = 2,
        start_frames: int = 4,
        start_window: int = 6,
        end_silence: float = 0.27,
        pre_roll: float = 0.3,
        max_seconds: float = 10.0,
    ) -> None:
        from pocketsphinx import Vad

        self._vad = Vad(aggressiveness, RATE, FRAME_SECONDS)
        self.start_frames = start_frames
        self.end_frames = max(1, round(end_silence / FRAME_SECONDS))
        self.max_frames = round(max_seconds / FRAME_SECONDS)
        self._window: deque[bool] = deque(maxlen=start_window)
        self._pre: deque[bytes] = deque(maxlen=max(start_window, round(pre_roll / FRAME_SECONDS)))
        self.in_speech = False
        self._silent = 0
        self._length = 0
        self._last_speech = 0.0
        self.time = 0.0

    def is_speech(self, frame: Samples) -> bool:
        return bool(self._vad.is_speech(frame.tobytes()))

    def push(self, frame: Samples) -> list[SegmentEvent]:
        """Feed one frame of `FRAME_SAMPLES`; what it starts, continues or ends."""
        data = frame.tobytes()
        self.time += FRAME_SECONDS
        speech = bool(self._vad.is_speech(data))
        if not self.in_speech:
            self._window.append(speech)
            self._pre.append(data)
            if sum(self._window) < self.start_frames:
                return []
            self.in_speech, self._silent, self._length = True, 0, len(self._pre)
            self._last_speech = self.time
            audio = b"".join(self._pre)
            self._pre.clear()
            self._window.clear()
            return [SegmentEvent("start", audio, self.time)]
        self._length += 1
        if speech:
            self._silent = 0
            self._last_speech = self.time
        else:
            self._silent += 1
        events = [SegmentEvent("audio", data, self.time)]
        if self._silent >= self.end_frames or self._length >= self.max_frames:
            events.append(self.end())
        return events

    def end(self) -> SegmentEvent:
        """End the utterance now (the stream ended, or the robot started speaking)."""
        self.in_speech = False
        self._silent = self._length = 0
        return SegmentEvent("end", b"", self._last_speech)

    def reset(self) -> None:
        """Forget the frames heard so far (the microphone was gated)."""
        self.in_speech = False
        self._window.clear()
        self._pre.clear()
        self._silent = self._length = 0
