"""Fault: WAV files whose headers lie, and files that are not files.

Injected (through `cyborg listen` and `demo --audio`, each in its own process under
a 1.5 GB address-space limit): a sample rate of 1 Hz in a 40 KB file (it used
2.5 GB, then MemoryError), 0 Hz (ValueError), 4,294,967,291 Hz (640 GiB asked
for), 0 channels, a 4 GB data claim in a small file (MemoryError), a file cut
inside a frame (ValueError), a FIFO (hung), a device (/dev/zero), an hour of sound.
Expected: one clean line naming the file (or, for the cut and the over-claimed
file, the whole frames it holds are read), no traceback, no MemoryError, no hang.
"""

from __future__ import annotations

import os
import struct
from pathlib import Path

import pytest

from cyborg.voice.audio import MAX_RATE, MIN_RATE, read_wav
from tests.faults.cli_process import limited, run_cyborg

ADDRESS_SPACE = 1536 * 1024 * 1024
"""Enough for the interpreter with numpy and scipy; far from what the lies asked for."""


def wav_bytes(
    samples: bytes,
    *,
    rate: int = 16000,
    channels: int = 1,
    width: int = 2,
    claim: int | None = None,
) -> bytes:
    """A PCM WAV whose header says `rate`, `channels`, `width` and a data size of `claim`
    (default: the real one), followed by `samples`."""
    size = len(samples) if claim is None else claim
    fmt = struct.pack(
        "<HHIIHH",
        1,
        channels,
        rate,
        (rate * channels * width) & 0xFFFFFFFF,
        channels * width,
        8 * width,
    )
    body = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt
    body += b"data" + struct.pack("<I", size) + samples
    return b"RIFF" + struct.pack("<I", min(4 + len(body), 0xFFFFFFFF)) + body


def _listen(tmp_path: Path, file: Path) -> tuple[int, str]:
    done = run_cyborg(
        tmp_path / "home",
        "listen",
        str(file),
        preexec=limited(address_space=ADDRESS_SPACE),
        timeout=60,
    )
    assert "Traceback" not in done.stderr and "MemoryError" not in done.stderr, done.stderr[-800:]
    return done.returncode, done.stderr


@pytest.mark.parametrize(
    ("rate", "channels"),
    [(1, 1), (0, 1), (4_294_967_291, 1), (MIN_RATE - 1, 1), (MAX_RATE + 1, 1), (16000, 0)],
)
def test_a_lying_header_is_one_clean_error(tmp_path: Path, rate: int, channels: int) -> None:
    file = tmp_path / "lie.wav"
    file.write_bytes(wav_bytes(b"\x00\x01" * 20_000, rate=rate, channels=channels))
    code, err = _listen(tmp_path, file)
    assert code == 1 and f"cyborg: error: {file}" in err, err


def test_an_hour_of_sound_is_refused_before_it_is_read(tmp_path: Path) -> None:
    file = tmp_path / "long.wav"
    file.write_bytes(wav_bytes(bytes(2 * 8000 * 3600), rate=8000))
    code, err = _listen(tmp_path, file)
    assert code == 1 and "cut the recording" in err, err


@pytest.mark.parametrize("cut", [0, 1, 3])
def test_a_cut_or_over_claimed_file_reads_its_whole_frames(tmp_path: Path, cut: int) -> None:
    samples = bytes(4 * 16000 + cut)  # one second of stereo 16-bit, then `cut` stray bytes
    claimed = wav_bytes(samples, channels=2, claim=4_000_000_000)
    file = tmp_path / "cut.wav"
    file.write_bytes(claimed)
    assert len(read_wav(file)) == 16000
    if cut != 3:
        return  # the recogniser's start-up is slow: the command once is enough
    done = run_cyborg(
        tmp_path / "home", "listen", str(file), preexec=limited(address_space=ADDRESS_SPACE)
    )
    assert done.returncode == 0, done.stderr[-800:]
    assert done.stdout == f"{file}: no speech recognised\n"


def test_a_fifo_and_a_device_are_refused_at_once(tmp_path: Path) -> None:
    fifo = tmp_path / "ears.wav"
    os.mkfifo(fifo)
    for file in (fifo, Path("/dev/zero")):
        code, err = _listen(tmp_path, file)
        assert code == 1 and f"{file} is not a regular file" in err, err
    done = run_cyborg(tmp_path / "home", "demo", "--audio", str(fifo), timeout=60)
    assert done.returncode == 1 and f"{fifo} is not a regular file" in done.stderr, done.stderr
