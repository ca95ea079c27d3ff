"""Speech made once per test session with espeak-ng (the recogniser's tests hear it)."""

from __future__ import annotations

import shutil
from functools import cache

import pytest

from cyborg.voice.audio import Samples

# missing parts skip here and fail in CI (tests/conftest.py's MISSING_PART)
pytest.importorskip("pocketsphinx", reason="needs audio: pip install 'cyborg[voice]'")
if shutil.which("espeak-ng") is None:
    pytest.skip("needs espeak-ng (apt-get install espeak-ng)", allow_module_level=True)


@cache
def spoken(text: str, voice: str = "en-us", speed: int = 160) -> Samples:
    from cyborg.voice.synthesis import synthesise

    return synthesise(text, voice, speed)
