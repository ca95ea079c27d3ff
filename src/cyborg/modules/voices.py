"""How the text-to-speech node makes sound: espeak-ng, WAV files, or just the time it takes.

- `TimedVoice`: no audio; waits the estimated speaking time on the node clock
  (always used on simulated time, and on wall time when espeak-ng is missing).
- `EspeakVoice`: runs `espeak-ng`, to the sound device when there is one, else
  into a WAV file per utterance under `<home>/speech/`. The process is killed
  when the utterance is cut, or when it overruns (it never hangs the node).
"""

from __future__ import annotations

import asyncio
import contextlib
import glob
import os
import shutil
from pathlib import Path
from typing import Protocol

from cyborg.modules.speech import speaking_time
from cyborg.node.api import Node


class Voice(Protocol):
    description: str

    async def speak(self, text: str) -> None:
        """Say `text`; returns once it is said; cancelling it stops the sound at once."""


class TimedVoice:
    def __init__(self, node: Node, words_per_minute: float) -> None:
        self.node = node
        self.words_per_minute = words_per_minute
        self.description = f"timed ({words_per_minute:.0f} words per minute, no audio)"

    async def speak(self, text: str) -> None:
        await self.node.sleep(speaking_time(text, self.words_per_minute))


def has_sound_device() -> bool:
    """A playback device or a sound server is reachable (ALSA, PulseAudio, PipeWire)."""
    if glob.glob("/dev/snd/pcmC*p"):
        return True
    runtime = os.environ.get("XDG_RUNTIME_DIR", "")
    return bool(
        os.environ.get("PULSE_SERVER")
        or (runtime and (Path(runtime, "pulse", "native").exists()))
        or (runtime and Path(runtime, "pipewire-0").exists())
    )


class EspeakVoice:
    def __init__(
        self,
        node: Node,
        executable: str,
        words_per_minute: float,
        wav_dir: Path | None,
    ) -> None:
        self.node = node
        self.executable = executable
        self.words_per_minute = words_per_minute
        self.wav_dir = wav_dir
        self._count = 0
        where = f"WAV files in {wav_dir}" if wav_dir else "the sound device"
        self.description = f"espeak-ng to {where}"

    async def speak(self, text: str) -> None:
        args = [self.executable, "-s", str(int(self.words_per_minute))]
        if self.wav_dir is not None:
            self.wav_dir.mkdir(parents=True, exist_ok=True)
            self._count += 1
            args += ["-w", str(self.wav_dir / f"utterance-{os.getpid()}-{self._count:04d}.wav")]
        args += ["--", text]
        proc = await asyncio.create_subprocess_exec(
            *args, stdout=asyncio.subprocess.DEVNULL, stderr=asyncio.subprocess.DEVNULL
        )
        limit = 5.0 + 3.0 * speaking_time(text, self.words_per_minute)
        try:
            await asyncio.wait_for(proc.wait(), limit)
        except TimeoutError:
            self.node.log.warning("espeak-ng overran %.1f s: stopped", limit)
        finally:
            if proc.returncode is None:
                with contextlib.suppress(ProcessLookupError):
                    proc.kill()
                with contextlib.suppress(Exception):
                    await asyncio.shield(proc.wait())


def choose_voice(node: Node, kind: str, words_per_minute: float, home: Path) -> Voice:
    """`kind`: 'auto', 'espeak' (sound device), 'wav', or 'timed'.

    On simulated time only 'timed' makes sense (audio runs on wall time), so
    'auto' picks it; on wall time 'auto' picks espeak-ng when installed, to the
    sound device when there is one, else to WAV files.
    """
    if kind not in ("auto", "espeak", "wav", "timed"):
        raise ValueError(f"unknown voice {kind!r}: use auto, espeak, wav or timed")
    executable = shutil.which("espeak-ng")
    if kind == "timed" or (kind == "auto" and (node.clock.simulated or executable is None)):
        return TimedVoice(node, words_per_minute)
    if executable is None:
        node.log.warning("espeak-ng is not installed: speaking without audio")
        return TimedVoice(node, words_per_minute)
    to_wav = kind == "wav" or (kind == "auto" and not has_sound_device())
    return EspeakVoice(node, executable, words_per_minute, home / "speech" if to_wav else None)
