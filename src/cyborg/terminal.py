"""Text on its way to a terminal: control characters and lone surrogates made visible.

Speech, place names and error messages can hold anything a user, a web page or
a damaged file put there. Written raw, an escape sequence clears the screen,
sets the window title or paints a fake message; a lone surrogate cannot be
encoded and the whole line is lost. `safe` shows each such character as an
escape (`\\x1b`, `\\u202e`, `\\udce9`), so the text is complete and inert.
"""

from __future__ import annotations

import os
import re

_UNSAFE = re.compile(
    "[\x00-\x08\x0a-\x1f\x7f-\x9f"  # C0 (tab kept) and C1 controls, DEL
    "\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069"  # bidirectional overrides
    "\ud800-\udfff]"  # lone surrogates (from undecodable bytes)
)


def _escape(match: re.Match[str]) -> str:
    code = ord(match.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def safe(text: object) -> str:
    """`text` with every character that could steer a terminal shown as an escape."""
    return _UNSAFE.sub(_escape, str(text))


def undecodable(arg: str) -> str | None:
    """For a command-line argument holding bytes that are not UTF-8 (Python keeps them as
    lone surrogates), the bytes as the user would type them (`caf\\xe9`); else None."""
    try:
        arg.encode("utf-8")
    except UnicodeEncodeError:
        return repr(os.fsencode(arg))[2:-1]
    return None
