"""The detector finds utterances in sound and ignores silence and quiet noise."""

from __future__ import annotations

import numpy as np

from cyborg.voice.audio import RATE, add_noise, frames, speech_bounds
from cyborg.voice.vad import Segmenter
from tests.voice.speech import spoken


def _segments(samples: np.ndarray, **options: float) -> list[tuple[float, float]]:
    segmenter = Segmenter(**options)  # type: ignore[arg-type]
    found: list[tuple[float, float]] = []
    start = 0.0
    for frame in frames(samples):
        for event in segmenter.push(frame):
            if event.kind == "start":
                start = event.time
            elif event.kind == "end":
                found.append((start, event.time))
    if segmenter.in_speech:
        found.append((start, segmenter.end().time))
    return found


def test_one_utterance_is_found_where_the_speech_is() -> None:
    samples = spoken("where is the cafeteria")
    begin, end = speech_bounds(samples)
    [(start, stop)] = _segments(samples)
    assert begin <= start <= begin + 0.25  # a few frames to be sure it is speech
    assert abs(stop - end) <= 0.1


def test_two_utterances_with_a_pause_are_two() -> None:
    one, two = spoken("hello robot"), spoken("tell me a joke")
    pause = np.zeros(RATE, np.int16)
    assert len(_segments(np.concatenate([one, pause, two]))) == 2


def test_silence_and_quiet_noise_are_not_speech() -> None:
    silence = np.zeros(3 * RATE, np.int16)
    assert _segments(silence) == []
    hum = add_noise(np.full(3 * RATE, 3000, np.int16), 40.0, np.random.default_rng(1))
    quiet = (hum.astype(np.int32) - 3000).astype(np.int16)  # noise 40 dB below a loud tone
    assert _segments(quiet) == []


def test_an_utterance_that_never_ends_is_cut_at_max_seconds() -> None:
    long = np.concatenate([spoken("where is the cafeteria")[8000:-12000]] * 6)
    found = _segments(long, max_seconds=2.0)
    assert found and max(stop - start for start, stop in found) <= 2.0 + 0.31
