"""Split a Cairn line into words as a POSIX shell would, in linear time.

`shlex.split` gives the quoting Cairn lines need ("Name with spaces", 'single',
backslash escapes) but reads one character at a time through a state machine
whose token grows by string concatenation: a 1 MB name took 21 s, 4 MB over two
minutes. This splitter gives the same words (and the same two errors) from a
few regular expressions that each move over the line once.
"""

from __future__ import annotations

import re

_BLANKS = re.compile(r"[ \t\r\n]+")
"""What separates words: shlex's whitespace (not \\v, \\f or other Unicode spaces)."""
_QUOTING = re.compile(r"['\"\\]")
_QUOTED_REST = re.compile(r'[^"\\]*(?:\\[\s\S][^"\\]*)*')
_PIECE = re.compile(
    r"""
      (?P<blank>[ \t\r\n]+)
    | '(?P<single>[^']*)'
    | "(?P<double>[^"\\]*(?:\\[\s\S][^"\\]*)*)"
    | \\(?P<escaped>[\s\S])
    | (?P<plain>[^ \t\r\n'"\\]+)
    """,
    re.VERBOSE,
)
_DOUBLE_ESCAPE = re.compile(r'\\([\\"])')
"""Inside double quotes a backslash escapes only `\\` and `"`; before anything else
it stays."""


def split_words(line: str) -> list[str]:
    """The words of `line` (as `shlex.split(line)`); ValueError "No closing quotation"
    or "No escaped character" as shlex raises them."""
    if _QUOTING.search(line) is None:  # most lines: plain words, split in C
        return [word for word in _BLANKS.split(line) if word]
    words: list[str] = []
    parts: list[str] = []
    in_word = False
    position, end = 0, len(line)
    while position < end:
        match = _PIECE.match(line, position)
        if match is None:
            raise ValueError(_unfinished(line, position))
        position = match.end()
        kind = match.lastgroup
        if kind == "blank":
            if in_word:
                words.append("".join(parts))
                parts, in_word = [], False
            continue
        in_word = True
        text = match.group(kind or "plain")
        parts.append(_DOUBLE_ESCAPE.sub(r"\1", text) if kind == "double" else text)
    if in_word:
        words.append("".join(parts))
    return words


def _unfinished(line: str, position: int) -> str:
    """shlex's complaint about the quote or backslash at `position` that nothing ends:
    a backslash last in the line (alone or inside double quotes) has nothing to escape."""
    if line[position] == '"':
        rest = _QUOTED_REST.match(line, position + 1)
        if rest is not None and rest.end() < len(line):  # stopped at a final backslash
            return "No escaped character"
    if line[position] == "\\":
        return "No escaped character"
    return "No closing quotation"


__all__ = ["split_words"]
