"""Sound as the recogniser wants it: 16 kHz mono 16-bit samples, in 30 ms frames."""

from __future__ import annotations

import os
import stat
import wave
from math import gcd
from pathlib import Path
from typing import BinaryIO

import numpy as np
from numpy.typing import NDArray

from cyborg.errors import CyborgError

RATE = 16000
"""Samples per second the recognisers and the voice activity detector work at."""
FRAME_SAMPLES = 480
"""30 ms at 16 kHz: the detector's frame."""

Samples = NDArray[np.int16]


MIN_RATE, MAX_RATE = 4_000, 384_000
"""Sample rates read (Hz): below 4 kHz is not speech; a header outside the range is
damaged or hostile (1 Hz turned 40 KB into 2.5 GB of resampled sound)."""
MAX_CHANNELS = 16
MAX_SECONDS = 600.0
"""The longest recording read: ten minutes (9.6 million samples at 16 kHz)."""
MAX_DATA_BYTES = 64 * 1024 * 1024
"""The most sample bytes read (64 MiB: 11 minutes of 48 kHz 16-bit mono), so that the
conversions stay within a few hundred megabytes."""


def read_wav(path: Path) -> Samples:
    """A WAV file's samples at 16 kHz mono; a file that is not a readable PCM WAV, or
    whose header claims what no recording of speech has, is one clear error naming it.

    The header is checked against the file before anything is allocated: the rate,
    channels and sample width against the ranges above, the data size against the
    bytes the file really holds (a cut file is read up to its last whole frame). Only
    regular files are read: a FIFO or a device would block or never end.
    """
    with _open_regular(path) as handle:
        try:
            with wave.open(handle, "rb") as wav:
                channels, width, rate = wav.getnchannels(), wav.getsampwidth(), wav.getframerate()
                _check_format(path, channels, width, rate)
                frame = channels * width
                held = (os.fstat(handle.fileno()).st_size - handle.tell()) // frame
                count = min(wav.getnframes(), held)
                _check_length(path, count, frame, rate)
                raw = wav.readframes(count)
        except (wave.Error, EOFError) as exc:
            why = f" ({exc})" if str(exc) else ""
            raise CyborgError(f"{path}: not a PCM WAV file{why}") from exc
        except OSError as exc:
            raise CyborgError(f"{path}: cannot read ({exc.strerror or exc})") from exc
    raw = raw[: len(raw) // frame * frame]  # a file cut inside a frame
    if width == 1:
        data = (np.frombuffer(raw, np.uint8).astype(np.float32) - 128.0) * 256.0
    elif width == 2:
        data = np.frombuffer(raw, "<i2").astype(np.float32)
    else:
        data = np.frombuffer(raw, "<i4").astype(np.float32) / 65536.0
    if channels > 1:
        data = data.reshape(-1, channels).mean(axis=1)
    return to_int16(resample(data, rate))


def _open_regular(path: Path) -> BinaryIO:
    """`path` open for reading if it is a regular file (opened without blocking, so a
    FIFO is refused rather than waited on)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except FileNotFoundError as exc:
        raise CyborgError(f"{path}: no such file") from exc
    except OSError as exc:
        raise CyborgError(f"{path}: cannot read ({exc.strerror or exc})") from exc
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        what = "a folder" if stat.S_ISDIR(mode) else "not a regular file (a pipe or a device)"
        raise CyborgError(f"{path} is {what}: give a .wav recording")
    os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")


def _check_format(path: Path, channels: int, width: int, rate: int) -> None:
    if width not in (1, 2, 4):
        raise CyborgError(f"{path}: {8 * width}-bit samples are not supported (8, 16, 32)")
    if not 1 <= channels <= MAX_CHANNELS:
        raise CyborgError(f"{path}: {channels} channels: a recording has 1-{MAX_CHANNELS}")
    if not MIN_RATE <= rate <= MAX_RATE:
        raise CyborgError(
            f"{path}: a sample rate of {rate} Hz is not a recording's "
            f"({MIN_RATE:,}-{MAX_RATE:,} Hz are read)"
        )


def _check_length(path: Path, count: int, frame: int, rate: int) -> None:
    seconds = count / rate
    if seconds > MAX_SECONDS or count * frame > MAX_DATA_BYTES:
        raise CyborgError(
            f"{path}: {seconds:,.0f} s of sound ({count * frame:,} bytes) is more than "
            f"{MAX_SECONDS:.0f} s or {MAX_DATA_BYTES // 2**20} MiB: cut the recording"
        )


def resample(data: NDArray[np.float32], rate: int) -> NDArray[np.float32]:
    """`data` sampled at `rate` as 16 kHz (polyphase filter: no aliasing)."""
    if rate == RATE or len(data) == 0:
        return data
    from scipy.signal import resample_poly

    common = gcd(rate, RATE)
    return np.asarray(resample_poly(data, RATE // common, rate // common), np.float32)


def to_int16(data: NDArray[np.floating]) -> Samples:
    return np.clip(np.rint(data), -32768, 32767).astype(np.int16)


def write_wav(path: Path, samples: Samples) -> None:
    with wave.open(str(path), "wb") as wav:
        wav.setnchannels(1)
        wav.setsampwidth(2)
        wav.setframerate(RATE)
        wav.writeframes(samples.astype("<i2").tobytes())


def add_noise(samples: Samples, snr_db: float, rng: np.random.Generator) -> Samples:
    """`samples` with white noise at `snr_db` below the speech's power (measured over
    the samples louder than 1 % of full scale, so leading silence does not count)."""
    data = samples.astype(np.float64)
    loud = data[np.abs(data) > 327.0]
    power = float(np.mean(loud**2)) if len(loud) else 1.0
    noise = rng.normal(0.0, np.sqrt(power / 10 ** (snr_db / 10.0)), len(data))
    return to_int16(data + noise)


def frames(samples: Samples, size: int = FRAME_SAMPLES) -> list[Samples]:
    """`samples` cut into frames of `size`, the last one padded with silence."""
    count = -(-len(samples) // size)
    padded = np.zeros(count * size, np.int16)
    padded[: len(samples)] = samples
    return [padded[i * size : (i + 1) * size] for i in range(count)]


def speech_bounds(samples: Samples, threshold: float = 327.0) -> tuple[float, float]:
    """Seconds where the sound first and last exceeds `threshold` (1 % of full scale):
    where a clean recording's speech starts and ends."""
    loud = np.flatnonzero(np.abs(samples.astype(np.int32)) > threshold)
    if len(loud) == 0:
        return 0.0, 0.0
    return loud[0] / RATE, (loud[-1] + 1) / RATE
