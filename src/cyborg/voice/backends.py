"""Recognisers behind one interface, so a stronger one can replace the default.

- `pocketsphinx` (default): offline, its US English model ships in the wheel; it
  searches only the robot's grammar (`Vocabulary.jsgf`) and decodes while the user
  speaks, so an utterance's end costs little.
- `vosk`: a Kaldi model from a folder the user gives (`--model DIR`), restricted
  to the vocabulary's phrases.
- `whisper`: faster-whisper with a CTranslate2 model folder (`--model DIR`), told
  the vocabulary as its prompt; it decodes each utterance once it ended.

None of them fetches anything: a missing package or model folder is one line.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from cyborg.errors import CyborgError, NotAvailableError
from cyborg.voice.audio import RATE
from cyborg.voice.vocabulary import Vocabulary

BACKENDS = ("pocketsphinx", "vosk", "whisper")
SEARCHES = ("lm", "grammar")
NOISE_FLOOR = 150.0
"""Standard deviation of the white noise added before pocketsphinx (-47 dB below full
scale, a quiet microphone's own noise). Its features are ill-defined on a file's digital
silence: on 90 clean espeak-ng recordings 65 were understood without it, 76 with a floor
of 30 and 77 with 150; a live microphone has such a floor already."""
CMN_SHIFT = 1.5
"""How far the first cepstral mean may move in one utterance before it is decoded again:
pocketsphinx normalises each frame by a running mean that starts from a generic one, so
the first utterances on a new channel are heard through the wrong mean."""
"""pocketsphinx's searches: a trigram model of the robot's sentences, or their grammar."""


@dataclass(frozen=True, slots=True)
class Transcript:
    text: str
    confidence: float
    """In [0, 1]: the recogniser's posterior where it has one."""


class Recogniser(Protocol):
    name: str

    def known(self, word: str) -> bool:
        """Whether the recogniser can hear `word` (its dictionary has it)."""

    def set_vocabulary(self, vocabulary: Vocabulary) -> None:
        """Listen for `vocabulary` from the next utterance on."""

    def start(self) -> None:
        """An utterance starts."""

    def feed(self, audio: bytes) -> None:
        """16 kHz mono 16-bit samples of the utterance."""

    def finish(self) -> Transcript | None:
        """The utterance ended: what was said, or None when nothing was recognised."""


class PocketsphinxRecogniser:
    name = "pocketsphinx"

    def __init__(self, model_dir: Path | None = None, search: str = "lm") -> None:
        if search not in SEARCHES:
            raise CyborgError(f"unknown search {search!r} (known: {', '.join(SEARCHES)})")
        self.search = search
        try:
            from pocketsphinx import Config, Decoder, get_model_path
        except ImportError as exc:
            raise NotAvailableError(
                "pocketsphinx is not installed: pip install 'cyborg[voice]'"
            ) from exc
        # dither: a recording's digital silence (exact zeros) has no spectrum to normalise;
        # real microphones never give it, files written by programs often do
        config = Config(lm=None, loglevel="FATAL", dither=True, seed=18)
        if model_dir is not None:
            hmm, dictionary = model_dir / "acoustic-model", model_dir / "dictionary.dict"
            if not hmm.is_dir() or not dictionary.is_file():
                raise CyborgError(
                    f"{model_dir}: not a pocketsphinx model (needs acoustic-model/ and "
                    "dictionary.dict)"
                )
        else:
            base = Path(get_model_path()) / "en-us"
            hmm, dictionary = base / "en-us", base / "cmudict-en-us.dict"
        config["hmm"], config["dict"] = str(hmm), str(dictionary)
        self._decoder = Decoder(config)
        self._active = False
        self._in_utterance = False
        self._audio: list[bytes] = []
        self._rng = np.random.default_rng(18)
        self._cmn_before: list[float] = []
        self.redecoded = 0
        """Utterances decoded a second time because the channel's mean moved."""

    def known(self, word: str) -> bool:
        return self._decoder.lookup_word(word) is not None

    def set_vocabulary(self, vocabulary: Vocabulary) -> None:
        if self._in_utterance:
            self._decoder.end_utt()
            self._in_utterance = False
        if self.search == "grammar":
            self._decoder.add_jsgf_string("cyborg", vocabulary.jsgf())
        else:
            import tempfile

            from pocketsphinx import NGramModel

            with tempfile.NamedTemporaryFile("w", suffix=".arpa") as file:
                file.write(vocabulary.arpa())
                file.flush()
                model = NGramModel(self._decoder.config, self._decoder.logmath, file.name)
            self._decoder.add_lm("cyborg", model)
        self._decoder.activate_search("cyborg")
        self._active = True

    def start(self) -> None:
        if not self._active:
            raise CyborgError("the recogniser has no vocabulary yet")
        if self._in_utterance:
            self._decoder.end_utt()
        self._cmn_before = self._cmn()
        self._audio = []
        self._decoder.start_utt()
        self._in_utterance = True

    def feed(self, audio: bytes) -> None:
        samples = np.frombuffer(audio, np.int16).astype(np.float64)
        samples += self._rng.normal(0.0, NOISE_FLOOR, len(samples))
        audio = np.clip(samples, -32768, 32767).astype(np.int16).tobytes()
        self._audio.append(audio)
        self._decoder.process_raw(audio, False, False)

    def _cmn(self) -> list[float]:
        return [float(x) for x in self._decoder.get_cmn(False).split(",")]

    def finish(self) -> Transcript | None:
        if not self._in_utterance:
            return None
        self._decoder.end_utt()
        self._in_utterance = False
        if abs(self._cmn()[0] - self._cmn_before[0]) > CMN_SHIFT:
            # the cepstral mean (the channel: microphone, room, voice) was far from what this
            # utterance had: decode it again with the mean it just taught the decoder
            self.redecoded += 1
            self._decoder.start_utt()
            self._decoder.process_raw(b"".join(self._audio), False, False)
            self._decoder.end_utt()
        self._audio = []
        hyp = self._decoder.hyp()
        if hyp is None or not hyp.hypstr.strip():
            return None
        # the Python API gives the posterior as a probability already (an out-of-vocabulary
        # sentence read as the robot's words scored 6e-5, the robot's own 0.02 to 0.1)
        return Transcript(hyp.hypstr.strip(), float(min(1.0, max(0.0, hyp.prob))))


class _Buffered:
    """Collects an utterance's audio for recognisers that decode it whole."""

    def __init__(self) -> None:
        self._chunks: list[bytes] = []

    def start(self) -> None:
        self._chunks = []

    def feed(self, audio: bytes) -> None:
        self._chunks.append(audio)

    def _audio(self) -> bytes:
        audio, self._chunks = b"".join(self._chunks), []
        return audio


def _model_folder(model_dir: Path | None, backend: str, hint: str) -> Path:
    if model_dir is None:
        raise CyborgError(f"the {backend} recogniser needs a model folder: --model DIR ({hint})")
    if not model_dir.is_dir() or not any(model_dir.iterdir()):
        raise CyborgError(f"{model_dir}: no {backend} model there ({hint})")
    return model_dir


class VoskRecogniser(_Buffered):
    name = "vosk"

    def __init__(self, model_dir: Path | None) -> None:
        super().__init__()
        folder = _model_folder(model_dir, "vosk", "an unpacked model from alphacephei's list")
        try:
            import vosk
        except ImportError as exc:
            raise NotAvailableError("vosk is not installed: pip install vosk") from exc
        vosk.SetLogLevel(-1)
        try:
            self._model = vosk.Model(str(folder))
        except Exception as exc:
            raise CyborgError(f"{folder}: vosk cannot load this model ({exc})") from exc
        self._vosk = vosk
        self._phrases: list[str] = []
        self._words: set[str] | None = None

    def known(self, word: str) -> bool:
        return bool(self._model.find_word(word) >= 0)

    def set_vocabulary(self, vocabulary: Vocabulary) -> None:
        carriers = [" ".join(p.split()) for p in vocabulary.sentences]
        self._phrases = sorted(set(carriers) | set(vocabulary.words()))

    def finish(self) -> Transcript | None:
        grammar = json.dumps([*self._phrases, "[unk]"])
        recogniser = self._vosk.KaldiRecognizer(self._model, RATE, grammar)
        recogniser.SetWords(True)
        recogniser.AcceptWaveform(self._audio())
        result: dict[str, Any] = json.loads(recogniser.FinalResult())
        text = " ".join(w for w in result.get("text", "").split() if w != "[unk]")
        if not text:
            return None
        words = result.get("result", [])
        confidence = float(np.mean([w.get("conf", 0.0) for w in words])) if words else 0.5
        return Transcript(text, confidence)


class WhisperRecogniser(_Buffered):
    name = "whisper"

    def __init__(self, model_dir: Path | None) -> None:
        super().__init__()
        folder = _model_folder(
            model_dir, "whisper", "a CTranslate2 conversion such as faster-whisper-base.en"
        )
        try:
            from faster_whisper import WhisperModel
        except ImportError as exc:
            raise NotAvailableError(
                "faster-whisper is not installed: pip install faster-whisper"
            ) from exc
        try:
            self._model = WhisperModel(str(folder), device="cpu", compute_type="int8")
        except Exception as exc:
            raise CyborgError(f"{folder}: faster-whisper cannot load this model ({exc})") from exc
        self._prompt = ""

    def known(self, word: str) -> bool:
        return True  # an open vocabulary

    def set_vocabulary(self, vocabulary: Vocabulary) -> None:
        self._prompt = "Places: " + ", ".join(vocabulary.places) + "."

    def finish(self) -> Transcript | None:
        audio = np.frombuffer(self._audio(), np.int16).astype(np.float32) / 32768.0
        segments, _ = self._model.transcribe(
            audio, language="en", beam_size=1, initial_prompt=self._prompt or None
        )
        parts = list(segments)
        text = " ".join(s.text.strip() for s in parts).strip()
        if not text:
            return None
        logprob = float(np.mean([s.avg_logprob for s in parts]))
        return Transcript(text, float(min(1.0, math.exp(logprob))))


def make_recogniser(
    name: str = "pocketsphinx", model_dir: Path | None = None, search: str = "lm"
) -> Recogniser:
    """The recogniser called `name` (one of BACKENDS), its model from `model_dir`."""
    if name == "pocketsphinx":
        return PocketsphinxRecogniser(model_dir, search)
    if name == "vosk":
        return VoskRecogniser(model_dir)
    if name == "whisper":
        return WhisperRecogniser(model_dir)
    raise CyborgError(f"unknown recogniser {name!r} (known: {', '.join(BACKENDS)})")
