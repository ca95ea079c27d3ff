"""The real espeak-ng voice on wall time (skipped when espeak-ng is not installed)."""

from __future__ import annotations

import shutil
import wave
from pathlib import Path

import pytest

from cyborg import names
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.modules.speech import Speaker
from cyborg.modules.voices import EspeakVoice, TimedVoice, choose_voice
from tests.modules.helpers import speech_rig

needs_espeak = pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng")


@needs_espeak
def test_espeak_writes_a_wav_per_utterance_on_wall_time(tmp_path: Path) -> None:
    with EmbeddedSystem(simulated=False) as system:
        system.params[names.STATE_RESOURCES] = {"speaker": ["cyborg_joke"]}
        tts, _ = speech_rig(system, tmp_path)
        tts.voice = choose_voice(tts.node, "wav", 175, tmp_path)
        assert isinstance(tts.voice, EspeakVoice)
        speaker = Speaker(system.node("cyborg_joke"))
        assert system.run(speaker.say_and_wait("Do you know any funny jokes?", timeout=20))
        files = sorted((tmp_path / "speech").glob("*.wav"))
        assert len(files) == 1
        with wave.open(str(files[0])) as clip:
            assert clip.getnframes() / clip.getframerate() > 0.5


@needs_espeak
def test_cutting_stops_espeak_at_once(tmp_path: Path) -> None:
    with EmbeddedSystem(simulated=False) as system:
        tts, _ = speech_rig(system, tmp_path)
        voice = choose_voice(tts.node, "wav", 80, tmp_path)
        task = system.loop.create_task(voice.speak("a rather long sentence " * 400))
        system.run_for(0.2)
        task.cancel()
        system.run_until(lambda: task.done(), 2.0)
        assert task.cancelled()


def test_simulated_time_never_uses_audio(tmp_path: Path) -> None:
    with EmbeddedSystem() as system:
        node = system.node("cyborg_text_to_speech")
        assert isinstance(choose_voice(node, "auto", 160, tmp_path), TimedVoice)
        with pytest.raises(ValueError, match="unknown voice"):
            choose_voice(node, "loud", 160, tmp_path)
