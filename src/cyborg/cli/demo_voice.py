"""The demo's voice options: `--audio FILE.wav`, `--listen` (microphone), `--mute`.

Either adds the `speech_recognition` module to the embedded robot, fed by the
recording or the default microphone. With `--listen` the robot also speaks through
the sound device when there is one (one line says so when there is none);
`--mute` keeps it silent.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Coroutine
from typing import Any

from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher


def add_voice_options(parser: argparse.ArgumentParser) -> None:
    from cyborg.cli.listen_command import add_recogniser_options

    parser.add_argument(
        "--audio", metavar="FILE.wav", help="play a recording into the robot's ears"
    )
    parser.add_argument(
        "--listen", action="store_true", help="the robot hears you through the microphone"
    )
    parser.add_argument("--mute", action="store_true", help="the robot does not speak aloud")
    add_recogniser_options(parser)


def voice_config(
    args: argparse.Namespace, config: SystemConfig, say: Callable[[str], None]
) -> list[str] | None:
    """The demo's module list (None: the default one) and the voice modules' options."""
    if args.audio and args.listen:
        raise CyborgError("--audio and --listen both give the robot's ears: choose one")
    if args.mute:
        config.options.setdefault("text_to_speech", {})["voice"] = "timed"
    if not (args.audio or args.listen):
        return None
    from cyborg.cli.listen_command import recogniser_options

    if args.listen:
        from cyborg.voice.sources import default_input

        default_input()  # no microphone: one line before anything starts
    options = {"source": args.audio or "microphone", **recogniser_options(args)}
    config.options.setdefault("speech_recognition", {}).update(options)
    if args.listen and not args.mute:
        from cyborg.modules.voices import has_sound_device

        if has_sound_device():
            config.options.setdefault("text_to_speech", {}).setdefault("voice", "espeak")
        else:
            say("cyborg demo: no sound device: the robot's words are shown, not played (--mute)")
    return [*(n for n, spec in MODULES.items() if spec.default), "speech_recognition"]


async def after_audio(
    launcher: EmbeddedLauncher, consume: Coroutine[Any, Any, None], limit: float = 600.0
) -> None:
    """Run `consume` (the script) once the recording has been heard to its end."""
    hearing = launcher.modules["speech_recognition"]
    await launcher.user.wait_until(lambda: hearing.finished, limit, 0.1)
    await consume
