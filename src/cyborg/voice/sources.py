"""Where the module's sound comes from: a recording, or a microphone through PortAudio."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from cyborg.errors import CyborgError, NotAvailableError
from cyborg.voice.audio import FRAME_SAMPLES, RATE, Samples, frames, read_wav

FrameSink = Callable[[Samples], None]


class FileSource:
    """A WAV file played once into the sink at the node clock's pace (simulated time too)."""

    def __init__(self, path: Path, *, delay: float = 1.0, chunk: int = 10) -> None:
        self.path = path
        self.samples = read_wav(path)  # a bad file fails at start-up, in one line
        self.delay = delay
        self.chunk = chunk
        self.description = f"the recording {path}"

    async def run(self, sink: FrameSink, sleep: Callable[[float], Any]) -> None:
        await sleep(self.delay)
        pieces = frames(self.samples)
        for start in range(0, len(pieces), self.chunk):
            for frame in pieces[start : start + self.chunk]:
                sink(frame)
            await sleep(self.chunk * FRAME_SAMPLES / RATE)


def microphone_error(exc: BaseException) -> CyborgError:
    return NotAvailableError(f"no microphone: {exc}")


def default_input() -> str:
    """The name of the default input device; one clear error when there is none."""
    try:
        import sounddevice
    except OSError as exc:  # the library is there, PortAudio is not
        raise NotAvailableError(
            "no microphone: PortAudio is not installed (apt-get install libportaudio2)"
        ) from exc
    except ImportError as exc:
        raise NotAvailableError("no microphone: pip install 'cyborg[voice]'") from exc
    try:
        device: Any = sounddevice.query_devices(kind="input")
    except Exception as exc:  # PortAudioError, ValueError: no default input
        raise NotAvailableError("no microphone: this machine has no audio input device") from exc
    return str(device["name"])


def has_input() -> bool:
    """Whether a microphone can be opened (PortAudio and a default input device)."""
    try:
        default_input()
    except CyborgError:
        return False
    return True


class MicrophoneSource:
    """The default input device, 16 kHz mono, frames handed to the node's loop."""

    def __init__(self) -> None:
        self.description = f"the microphone {default_input()!r}"

    async def run(self, sink: FrameSink, sleep: Callable[[float], Any]) -> None:
        import sounddevice

        loop = asyncio.get_running_loop()
        queue: asyncio.Queue[Samples] = asyncio.Queue(maxsize=200)

        def arrived(data: Any, count: int, when: Any, status: Any) -> None:
            samples = np.frombuffer(bytes(data), np.int16).copy()
            loop.call_soon_threadsafe(_offer, queue, samples)

        try:
            stream = sounddevice.RawInputStream(
                samplerate=RATE,
                blocksize=FRAME_SAMPLES,
                channels=1,
                dtype="int16",
                callback=arrived,
            )
        except Exception as exc:
            raise microphone_error(exc) from exc
        with stream:
            while True:
                sink(await queue.get())


def _offer(queue: asyncio.Queue[Samples], samples: Samples) -> None:
    if queue.full():
        queue.get_nowait()  # behind: the oldest frame goes
    queue.put_nowait(samples)


def open_source(source: str | Path) -> FileSource | MicrophoneSource:
    """'microphone' (or 'mic') or the path of a WAV file."""
    if str(source) in ("microphone", "mic"):
        return MicrophoneSource()
    return FileSource(Path(source))
