"""What the package says (docstrings, --help, data files) speaks of the project alone:
no pointer to a document or a tracker outside the repository."""

from __future__ import annotations

import re
from pathlib import Path

import cyborg

SRC = Path(cyborg.__file__).resolve().parent
TEXT_SUFFIXES = {".py", ".yaml", ".js", ".html", ".css", ".md", ".tsv", ".txt", ".msg", ".srv"}
"""The package's text files: code, behaviours, the page, data and interface definitions."""
OUTSIDE = re.compile(
    r"digest section|digest's section|\(digest\s*$|digest [0-9]|thesis-digest|\b[Ii]ssues? #?[0-9]+"
)


def outside_pointers(text: str) -> list[int]:
    """The 1-based lines of `text` that point outside the repository."""
    return [n for n, line in enumerate(text.splitlines(), 1) if OUTSIDE.search(line)]


def test_no_source_points_outside_the_repository() -> None:
    found = []
    for path in sorted(SRC.rglob("*")):
        if path.is_file() and path.suffix in TEXT_SUFFIXES:
            text = path.read_text(encoding="utf-8", errors="replace")
            found += [f"{path.relative_to(SRC)}:{n}" for n in outside_pointers(text)]
    assert not found, found


def test_the_scan_sees_both_kinds() -> None:
    text = (
        "a\n(digest section 9)\nsince issue 28\nissues are fine\nan issue of taste\n"
        "the thesis (digest\n(digest 6)\nthe digest's section 4\nhashlib's hexdigest()\n"
    )
    assert outside_pointers(text) == [2, 3, 6, 7, 8]
