"""The music module (`cyborg_music`, action `/cyborg_music/music`).

Plays a short clip, then succeeds. On wall time with a player (`paplay`,
`aplay` or `ffplay`) and a sound device it plays a real WAV clip (a melody it
writes once to `<home>/music/clip.wav`, or `clip` if given); otherwise it
simulates the clip's duration. Preempted (a user talks), it stops at once:
the player process is killed. While playing it cheers the robot up a little
(`feedback` every `feedback_period` seconds; None to switch it off).
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import shutil
import struct
import wave
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.modules.intents import Intent
from cyborg.modules.self_talk import line
from cyborg.modules.speech import Speaker
from cyborg.modules.voices import has_sound_device
from cyborg.msgs.cyborg_controller import EmotionalFeedback, StateMachineAction, StateMachineResult
from cyborg.names import EMOTIONAL_FEEDBACK
from cyborg.node.actions import ServerGoal
from cyborg.node.api import Node

INTENTS = (
    Intent(
        "music_play",
        "music_play",
        (
            "play some music",
            "play a song",
            "sing me a song",
            "I want to hear music",
            "put on some music",
        ),
        "play some music",
        cues=("music", "song", "songs", "sing", "tune", "melody", "dance"),
    ),
)
PLAYERS: tuple[tuple[str, ...], ...] = (
    ("paplay",),
    ("aplay", "-q"),
    ("ffplay", "-nodisp", "-autoexit", "-loglevel", "quiet"),
)
_NOTES = (262, 294, 330, 349, 392, 440, 494, 523)


def write_clip(path: Path, seconds: float, rate: int = 16000) -> Path:
    """A little melody as 16-bit mono WAV (so no audio file has to ship)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    note_len = 0.25
    frames = bytearray()
    for i in range(max(1, int(seconds / note_len))):
        freq = _NOTES[(i * 3) % len(_NOTES)]
        for n in range(int(rate * note_len)):
            envelope = min(1.0, 8 * (note_len - n / rate))
            value = 0.3 * envelope * math.sin(2 * math.pi * freq * n / rate)
            frames += struct.pack("<h", int(value * 32767))
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(bytes(frames))
    return path


def find_player() -> tuple[str, ...] | None:
    for command in PLAYERS:
        found = shutil.which(command[0])
        if found:
            return (found, *command[1:])
    return None


class MusicModule:
    def __init__(
        self,
        node: Node,
        home: Path,
        *,
        duration: float = 20.0,
        clip: str | None = None,
        feedback: Sequence[float] | None = (0.02, 0.02, 0.0),
        feedback_period: float = 5.0,
        audio: bool | None = None,
    ) -> None:
        if not (math.isfinite(duration) and duration > 0):
            raise ValueError(f"music duration must be positive, got {duration!r}")
        self.node = node
        self.duration = duration
        self.feedback = tuple(float(v) for v in feedback) if feedback else None
        self.feedback_period = feedback_period
        self.player = find_player()
        wanted = (not node.clock.simulated) if audio is None else audio
        self.audio = bool(wanted and self.player and has_sound_device())
        self.clip = Path(clip) if clip else home / "music" / "clip.wav"
        self.plays = 0
        self.stopped = 0
        self._feedback_pub = node.publisher(EMOTIONAL_FEEDBACK, EmotionalFeedback)
        self.home = home
        self.speaker = Speaker(node)
        self._server = node.action_server("/cyborg_music/music", StateMachineAction, self.execute)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult:
        self.plays += 1
        # a short line first: 'play some music' got no reply at all (the music state holds
        # the speaker, and a visitor hears the clip only once the player starts)
        self.speaker.say(line("music", self.node.random, self._stored()))
        cheer = self.node.spawn(self._cheer(), name="music-feedback") if self.feedback else None
        try:
            if self.audio:
                await self._play()
            else:
                await self.node.sleep(self.duration)
        except asyncio.CancelledError:
            self.stopped += 1
            raise
        finally:
            if cheer is not None:
                cheer.cancel()
        return StateMachineResult("succeeded", "played")

    def _stored(self) -> list[str]:
        """The operator's `music` sentences (none: the defaults), read at each start."""
        from cyborg.navigation.database import NavigationDatabase

        try:
            with NavigationDatabase(self.home / "navigation.db", timeout=1.0) as db:
                return [s.text for s in db.sentences("music")]
        except CyborgError:
            return []

    async def _cheer(self) -> None:
        assert self.feedback is not None
        while True:
            await self.node.sleep(self.feedback_period)
            self._feedback_pub.publish(EmotionalFeedback(*self.feedback))

    async def _play(self) -> None:
        assert self.player is not None
        if not self.clip.exists():
            write_clip(self.clip, min(self.duration, 30.0))
        proc = await asyncio.create_subprocess_exec(
            *self.player,
            str(self.clip),
            stdout=asyncio.subprocess.DEVNULL,
            stderr=asyncio.subprocess.DEVNULL,
        )
        try:
            await asyncio.wait_for(proc.wait(), self.duration + 10.0)
        except TimeoutError:
            self.node.log.warning("music player overran: stopped")
        finally:
            if proc.returncode is None:
                with contextlib.suppress(ProcessLookupError):
                    proc.kill()
                with contextlib.suppress(Exception):
                    await asyncio.shield(proc.wait())
