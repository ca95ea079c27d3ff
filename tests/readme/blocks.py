"""The shell commands of a markdown file's fenced `sh` blocks, as a reader would type them.

A block is the text between "```sh" (or bash, shell, console) and "```". Each line is one
command, a line ending in a backslash continues on the next; a `#` that starts a word
outside quotes begins a comment; a trailing `&` runs the command in the background.
`key` is the command as the expectation table knows it: its words joined by one space,
so realigning a comment column in the README does not change it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

FENCE = re.compile(r"^\s*```\s*(sh|bash|shell|console)\s*$")
END = re.compile(r"^\s*```\s*$")


@dataclass(frozen=True)
class Command:
    text: str
    """The command as written, continuation lines joined, comment and `&` removed."""
    background: bool
    where: str
    """file:line of its first line."""

    @property
    def key(self) -> str:
        return " ".join(self.text.split())


@dataclass(frozen=True)
class Block:
    where: str
    """file:line of the opening fence."""
    commands: tuple[Command, ...]


def strip_comment(line: str) -> str:
    """`line` without a shell comment: a `#` at the start of a word, outside quotes."""
    quote = ""
    escaped = False
    for i, char in enumerate(line):
        if escaped:
            escaped = False
        elif char == "\\" and quote != "'":
            escaped = True
        elif quote:
            if char == quote:
                quote = ""
        elif char in "'\"":
            quote = char
        elif char == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip()
    return line.rstrip()


def commands_of(lines: list[str], name: str, first: int) -> tuple[Command, ...]:
    """The commands of a block's `lines`, the first of them on line `first` of `name`."""
    out: list[Command] = []
    parts: list[str] = []
    start = first
    for number, raw in enumerate(lines, first):
        line = strip_comment(raw)
        if not parts:
            start = number
        if line.endswith("\\"):
            parts.append(line[:-1].strip())
            continue
        parts.append(line.strip())
        text = " ".join(p for p in parts if p)
        parts = []
        if not text:
            continue
        background = text.endswith("&") and not text.endswith("&&")
        if background:
            text = text[:-1].rstrip()
        out.append(Command(text, background, f"{name}:{start}"))
    if parts:
        raise ValueError(f"{name}:{start}: a command ends in a backslash at the end of its block")
    return tuple(out)


def parse(path: Path, name: str | None = None) -> list[Block]:
    """Every fenced shell block of the markdown file `path` (named `name` in messages)."""
    label = name or path.name
    blocks: list[Block] = []
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if FENCE.match(lines[i]):
            opening = i
            body: list[str] = []
            i += 1
            while i < len(lines) and not END.match(lines[i]):
                body.append(lines[i])
                i += 1
            if i == len(lines):
                raise ValueError(f"{label}:{opening + 1}: a code block is never closed")
            commands = commands_of(body, label, opening + 2)
            if commands:
                blocks.append(Block(f"{label}:{opening + 1}", commands))
        i += 1
    return blocks
