"""The labelled conversations (src/cyborg/data/conversations): reading, checking, the split.

A conversation is what a visitor says to the robot, as a `cyborg demo --script`
(spoken lines and `/wait`, `/until`, `/event` stage directions), with what each line
should get and how the whole conversation should end. They were written from the
description of what a visitor should meet, before the code that passes them, and
split once into a development half (look at it, tune on it) and a test half (only
measured): `split.tsv` holds that split, and a test pins its hash.

File format (YAML, one file per topic)::

    topic: change_of_mind
    conversations:
      - id: mind-01
        lines:
          - hello
          - /wait 2
          - say: no wait, I want to go to el6 instead
            names: el6
            keeps_moving: true
        outcome: {reaches: el6, never_reaches: cafeteria}

A plain string is a script line; a mapping with `say` is a spoken line with
expectations (`LINE_KEYS`). Every spoken line is also expected to get a reply
within two simulated seconds that is not the fallback, unless it says
`fallback: ok`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from cyborg.errors import CyborgError

CONVERSATIONS = Path(__file__).resolve().parents[1] / "data" / "conversations"
"""Where a source checkout keeps the labelled set (an installed package has none)."""
SPLIT_FILE = "split.tsv"
HALVES = ("dev", "test")

LINE_KEYS: dict[str, str] = {
    "names": "the reply names this place (its name or an alias)",
    "direction": "the reply gives this place's direction (ahead/left/right/behind, from the "
    "robot's heading) and distance in metres, both matching the map",
    "says_time": "the reply tells the robot's clock time",
    "says_day": "the reply tells the robot's weekday",
    "mentions": "the reply contains one of these words",
    "fallback": "'ok': the fallback is an acceptable reply (an out-of-scope line)",
    "max_words": "the first reply has at most this many words",
    "state": "the robot enters this state within `within` seconds (default 5)",
    "within": "seconds for `state`",
    "keeps_moving": "the base goes on moving (at least 1 m in the next 6 s): no stop",
    "no_question_for": "no question of the robot's (joke, weather, ...) for this many seconds",
}
"""What a spoken line may expect (judged by `cyborg.bench.conversation_judge`)."""

OUTCOME_KEYS: dict[str, str] = {
    "reaches": "the robot comes within 1.5 m of this place",
    "ends_at": "the robot's last pose is within 1.5 m of this place",
    "never_reaches": "the robot never comes within 3 m of this place",
    "stays_after_arrival": "after its first arrival the robot moves less than 1 m for this "
    "many seconds (it waits for its visitor)",
    "visits": "the robot enters this state",
    "never_visits": "the robot never enters this state",
}
"""What a whole conversation may expect."""


@dataclass(frozen=True, slots=True)
class Line:
    """One script line; `spoken` lines carry what the reply should be."""

    text: str
    spoken: bool
    expect: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class Conversation:
    """A labelled conversation: the visitor's script and the expected records."""

    id: str
    topic: str
    lines: tuple[Line, ...]
    outcome: dict[str, Any]
    source: str

    @property
    def script(self) -> list[str]:
        """The lines as `cyborg demo --script` reads them."""
        return [line.text for line in self.lines]

    @property
    def spoken(self) -> list[Line]:
        """The visitor's lines (each judged), without the stage directions."""
        return [line for line in self.lines if line.spoken]


def _line(item: Any, where: str) -> Line:
    if isinstance(item, str):
        text = item.strip()
        return Line(text, bool(text) and not text.startswith(("/", "#")))
    if not isinstance(item, dict) or not isinstance(item.get("say"), str):
        raise CyborgError(
            f"{where}: a line is a string or a mapping with 'say' (a text: quote yes/no), "
            f"got {item!r}"
        )
    expect = {k: v for k, v in item.items() if k != "say"}
    unknown = sorted(set(expect) - set(LINE_KEYS))
    if unknown:
        raise CyborgError(f"{where}: unknown expectation {', '.join(unknown)}")
    if expect.get("fallback", "ok") != "ok":
        raise CyborgError(f"{where}: fallback can only be 'ok'")
    return Line(item["say"].strip(), True, expect)


def _conversation(item: Any, topic: str, source: str) -> Conversation:
    if not isinstance(item, dict) or not isinstance(item.get("id"), str):
        raise CyborgError(f"{source}: a conversation needs an id, got {item!r}")
    cid = item["id"]
    where = f"{source} {cid}"
    lines = item.get("lines")
    if not isinstance(lines, list) or not lines:
        raise CyborgError(f"{where}: 'lines' must be a non-empty list")
    outcome = item.get("outcome") or {}
    if not isinstance(outcome, dict):
        raise CyborgError(f"{where}: 'outcome' must be a mapping")
    unknown = sorted(set(outcome) - set(OUTCOME_KEYS))
    if unknown:
        raise CyborgError(f"{where}: unknown outcome {', '.join(unknown)}")
    extra = sorted(set(item) - {"id", "lines", "outcome", "about"})
    if extra:
        raise CyborgError(f"{where}: unknown field {', '.join(extra)}")
    parsed = tuple(_line(line, where) for line in lines)
    if not any(line.spoken for line in parsed):
        raise CyborgError(f"{where}: the visitor says nothing")
    return Conversation(cid, topic, parsed, outcome, source)


def read_file(path: Path) -> list[Conversation]:
    """The conversations of one topic file; a mistake is one clear error naming the file."""
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise CyborgError(f"cannot read {path.name}: {exc}") from exc
    if not isinstance(data, dict) or not isinstance(data.get("topic"), str):
        raise CyborgError(f"{path.name}: needs 'topic' and 'conversations'")
    items = data.get("conversations")
    if not isinstance(items, list):
        raise CyborgError(f"{path.name}: 'conversations' must be a list")
    return [_conversation(item, data["topic"], path.name) for item in items]


def read_all(folder: Path = CONVERSATIONS) -> list[Conversation]:
    """Every labelled conversation, in file then file order; ids must be unique."""
    conversations: list[Conversation] = []
    seen: dict[str, str] = {}
    for path in sorted(folder.glob("*.yaml")):
        for conversation in read_file(path):
            if conversation.id in seen:
                raise CyborgError(
                    f"{path.name}: id {conversation.id} also in {seen[conversation.id]}"
                )
            seen[conversation.id] = path.name
            conversations.append(conversation)
    return conversations


def read_split(folder: Path = CONVERSATIONS) -> dict[str, str]:
    """id -> 'dev' or 'test', as fixed once in split.tsv."""
    split: dict[str, str] = {}
    for number, raw in enumerate((folder / SPLIT_FILE).read_text("utf-8").splitlines(), 1):
        if not raw.strip() or raw.startswith("#"):
            continue
        cid, _, half = raw.partition("\t")
        if half not in HALVES:
            raise CyborgError(f"{SPLIT_FILE}:{number}: half must be dev or test, got {half!r}")
        split[cid] = half
    return split


def half(name: str, folder: Path = CONVERSATIONS) -> list[Conversation]:
    """The conversations of one half ('dev' or 'test'); one not in the split is an error."""
    split = read_split(folder)
    conversations = read_all(folder)
    missing = [c.id for c in conversations if c.id not in split]
    if missing:
        raise CyborgError(f"not in {SPLIT_FILE}: {', '.join(missing)}")
    return [c for c in conversations if split[c.id] == name]
