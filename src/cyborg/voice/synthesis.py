"""Speech made with espeak-ng, as the recogniser hears it: for benchmarks and tests."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from cyborg.errors import NotAvailableError
from cyborg.voice.audio import RATE, Samples, read_wav


def synthesise(
    text: str,
    voice: str = "en-us",
    speed: int = 160,
    *,
    lead: float = 0.5,
    trail: float = 0.8,
) -> Samples:
    """`text` spoken by espeak-ng's `voice` at `speed` words per minute, at 16 kHz, with
    `lead` and `trail` seconds of silence around it (a person pauses before and after)."""
    executable = shutil.which("espeak-ng")
    if executable is None:
        raise NotAvailableError("espeak-ng is not installed (apt-get install espeak-ng)")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "say.wav"
        subprocess.run(
            [executable, "-v", voice, "-s", str(speed), "-w", str(path), "--", text],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        speech = read_wav(path)
    return np.concatenate(
        [np.zeros(int(lead * RATE), np.int16), speech, np.zeros(int(trail * RATE), np.int16)]
    )
