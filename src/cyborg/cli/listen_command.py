"""`cyborg listen FILE.wav [--json]`: what the robot hears and understands in a recording.

Each utterance the detector finds is recognised against the robot's vocabulary
(its intents and the places of the navigation database) and read by the robot's
parser: the transcript, the recogniser's confidence, the event and the place.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.home import home_dir


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "listen",
        help="recognise the speech in a WAV file and say what the robot understood",
        description="Recognise each utterance in a WAV recording with the robot's vocabulary "
        "and show the transcript, its confidence, the event and the place.",
    )
    parser.add_argument("file", metavar="FILE.wav", help="a PCM WAV recording (any rate)")
    parser.add_argument("--json", action="store_true", help="one JSON object per utterance")
    add_recogniser_options(parser)
    parser.add_argument("--db", metavar="FILE", help="navigation database (default: in home)")
    parser.set_defaults(func=run_listen)


def add_recogniser_options(parser: argparse.ArgumentParser) -> None:
    from cyborg.voice.backends import BACKENDS, SEARCHES

    parser.add_argument(
        "--recogniser", choices=BACKENDS, default="pocketsphinx", help="default: pocketsphinx"
    )
    parser.add_argument("--model", metavar="DIR", help="the recogniser's model folder")
    parser.add_argument(
        "--search",
        choices=SEARCHES,
        default="lm",
        help="pocketsphinx: the robot's sentences as a language model (default) or a grammar",
    )


def recogniser_options(args: argparse.Namespace) -> dict[str, Any]:
    return {"recogniser": args.recogniser, "model": args.model, "search": args.search}


def run_listen(args: argparse.Namespace) -> int:
    from cyborg.navigation.database import NavigationDatabase
    from cyborg.voice.audio import read_wav
    from cyborg.voice.backends import make_recogniser
    from cyborg.voice.listener import Listener

    path = Path(args.file)
    samples = read_wav(path)
    db = Path(args.db) if args.db else home_dir() / "navigation.db"
    with NavigationDatabase(db, read_only=True) as database:
        places = database.locations()
    model = Path(args.model) if args.model else None
    if not getattr(args, "verbose", 0):
        logging.getLogger("cyborg.voice").setLevel(logging.ERROR)
    listener = Listener(make_recogniser(args.recogniser, model, args.search), places)
    heard = list(listener.hear(samples))
    for utterance in heard:
        if args.json:
            print(json.dumps(utterance.to_dict()))
        else:
            where = f" place={utterance.heard.place}" if utterance.heard.place else ""
            print(
                f"{utterance.start:6.2f}-{utterance.end:6.2f} s  {utterance.transcript!r} "
                f"({utterance.confidence:.2f}) -> event={utterance.heard.event or '-'}{where}"
            )
    if not heard and not args.json:
        print(f"{path}: no speech recognised")
    return 0


__all__ = ["CyborgError", "register"]
