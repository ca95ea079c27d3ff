"""Speech recognition through `cyborg listen`'s path, on speech synthesised by espeak-ng.

Utterances written for every intent and every default place, spoken in three
voices at two speeds, clean and with white noise at 20 and 10 dB SNR; each is
read by the same `Listener` as `cyborg listen` (detector, pocketsphinx with the
robot's grammar, the robot's parser). An utterance counts as understood when the
parser's intent (and, for navigation, the place) is the one meant.

Latency is from the end of the speech in the recording to the event: the
silence the detector waits for (audio time) plus the computing done after the
last frame (this process's CPU time: other programs on the machine do not
count). `speech.real_time_factor` is all computing over the audio's duration:
above 1 a live microphone would fall behind.
"""

from __future__ import annotations

import logging
import tempfile
import time
from pathlib import Path

import numpy as np

from cyborg.bench.registry import Figure, benchmark
from cyborg.voice.listener import Utterance

log = logging.getLogger("cyborg.bench.speech")

# (sentence, intent, place)
UTTERANCES: tuple[tuple[str, str, str | None], ...] = (
    ("stop", "stop", None),
    ("be quiet please", "stop", None),
    ("hello robot", "greeting", None),
    ("good morning", "greeting", None),
    ("goodbye", "goodbye", None),
    ("see you later", "goodbye", None),
    ("what can you do", "abilities", None),
    ("thank you", "thanks", None),
    ("what is your name", "name", None),
    ("tell me a joke", "joke_tell", None),
    ("do you know any jokes", "joke_tell", None),
    ("how is the weather", "weather_tell", None),
    ("let us take a selfie", "selfie_take", None),
    ("can we take a photo", "selfie_take", None),
    ("let us play simon says", "simon_says_play", None),
    ("follow me", "follower_follow", None),
    ("play some music", "music_play", None),
    ("sing me a song", "music_play", None),
    ("yes please", "yes", None),
    ("no thanks", "no", None),
    ("where is the cafeteria", "navigation_information", "cafeteria"),
    ("take me to the information desk", "navigation_command", "information desk"),
    ("how do i get to the main entrance", "navigation_information", "entrance"),
    ("go to entrance two", "navigation_command", "entrance 2"),
    ("where is el five", "navigation_information", "el5"),
    ("what do you think of el six", "navigation_feedback", "el6"),
    ("i am looking for the waiting area", "navigation_information", "waiting area"),
    ("take me to the elevator", "navigation_command", "elevator"),
    ("go home", "navigation_command", "home"),
    ("do you like the canteen", "navigation_feedback", "cafeteria"),
)
"""Every intent of the robot (and yes/no) and every default place."""

QUICK = (2, 9, 20, 25)
"""The short form's utterances (`cyborg bench --quick`)."""
VOICES = ("en-us", "en-gb", "en-us+f3")
SPEEDS = (140, 180)
CONDITIONS: tuple[tuple[str, float | None], ...] = (("clean", None), ("20db", 20.0), ("10db", 10.0))


def _understood(utterances: list[Utterance], intent: str, place: str | None) -> bool:
    return any(u.heard.intent == intent and u.heard.place == place for u in utterances)


@benchmark("speech")
def speech_bench(quick: bool) -> list[Figure]:
    import shutil

    from cyborg.errors import NotAvailableError
    from cyborg.navigation.database import NavigationDatabase
    from cyborg.voice.audio import RATE, add_noise, frames, speech_bounds
    from cyborg.voice.backends import make_recogniser
    from cyborg.voice.listener import Listener
    from cyborg.voice.synthesis import synthesise

    if shutil.which("espeak-ng") is None:
        log.warning("speech: espeak-ng is not installed, no figures")
        return []
    with tempfile.TemporaryDirectory() as folder:
        places = NavigationDatabase(Path(folder) / "navigation.db").locations()
    try:
        listener = Listener(make_recogniser(), places)
    except NotAvailableError as exc:
        log.warning("speech: %s, no figures", exc)
        return []
    chosen = [UTTERANCES[i] for i in QUICK] if quick else list(UTTERANCES)
    voices = VOICES
    speeds = SPEEDS[:1] if quick else SPEEDS
    conditions = CONDITIONS
    rng = np.random.default_rng(18)
    right = {name: 0 for name, _ in conditions}
    total = {name: 0 for name, _ in conditions}
    latencies: list[float] = []
    compute, audio_seconds = 0.0, 0.0
    misses: list[str] = []
    for text, intent, place in chosen:
        for voice in voices:
            for speed in speeds:
                clean = synthesise(text, voice, speed)
                _, speech_end = speech_bounds(clean)
                for name, snr in conditions:
                    samples = clean if snr is None else add_noise(clean, snr, rng)
                    heard: list[Utterance] = []
                    listener.segmenter.time = 0.0
                    for frame in frames(samples):
                        started = time.process_time()
                        got = listener.push(frame)
                        spent = time.process_time() - started
                        compute += spent
                        if got and name == "clean" and not heard:
                            latencies.append(
                                (listener.segmenter.time - speech_end) * 1000 + spent * 1000
                            )
                        heard.extend(got)
                    started = time.process_time()
                    heard.extend(listener.flush())
                    compute += time.process_time() - started
                    audio_seconds += len(samples) / RATE
                    total[name] += 1
                    if _understood(heard, intent, place):
                        right[name] += 1
                    else:
                        said = " / ".join(u.transcript for u in heard) or "-"
                        misses.append(f"{name} {voice} {speed}: {text!r} -> {said!r}")
    for line in misses:
        log.info("speech miss: %s", line)
    figures = [
        Figure(
            f"speech.intent_accuracy_{name}",
            100.0 * right[name] / max(1, total[name]),
            "%",
            f"{right[name]} of {total[name]}",
        )
        for name, _ in conditions
    ]
    figures.append(
        Figure(
            "speech.latency_end_of_speech_to_event_p50_ms",
            float(np.percentile(latencies, 50)) if latencies else float("nan"),
            "ms",
            f"clean, {len(latencies)} utterances; p90 "
            f"{float(np.percentile(latencies, 90)) if latencies else float('nan'):.0f} ms",
        )
    )
    figures.append(
        Figure(
            "speech.real_time_factor",
            compute / max(1e-9, audio_seconds),
            "x",
            f"{compute:.1f} s computing for {audio_seconds:.0f} s of audio",
        )
    )
    return figures
