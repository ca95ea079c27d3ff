"""Cairn lines are split as shlex splits them, in linear time.

`shlex.split` took 21 s on a 1 MB name and over two minutes on 4 MB (quadratic);
the splitter that replaced it must give the same words and errors on any line and
read a 4 MB name in well under a second.
"""

from __future__ import annotations

import shlex
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.maps.arnl_map import parse_cairn, parse_map
from cyborg.maps.cairn_words import split_words

MEGABYTES_4 = 4_000_000
QUOTING = st.sampled_from(list(" \t\r\n\v'\"\\"))
WORDS = st.text(st.sampled_from(list("abcXYZ019._-:#()")) | QUOTING, max_size=40)
ORDINARY = st.lists(
    st.text(st.sampled_from(list("abcXYZ019._-")), min_size=1).map(
        lambda word: shlex.quote(word) if word[0] in "._" else word
    )
    | st.text(st.sampled_from(list("abc 'x\\")), max_size=10).map(lambda w: f'"{w}"')
    | st.text(st.sampled_from(list('abc "x\\')), max_size=10).map(lambda w: f"'{w}'"),
    max_size=10,
).map(" ".join)


def _shlex(line: str) -> list[str] | str:
    try:
        return shlex.split(line, posix=True)
    except ValueError as exc:
        return f"error: {exc}"


def _ours(line: str) -> list[str] | str:
    try:
        return split_words(line)
    except ValueError as exc:
        return f"error: {exc}"


@settings(max_examples=400, deadline=None)
@given(ORDINARY)
def test_ordinary_cairn_lines_split_as_shlex_splits_them(line: str) -> None:
    assert _ours(line) == _shlex(line)


@settings(max_examples=400, deadline=None)
@given(WORDS)
def test_any_quoting_splits_and_fails_as_shlex_does(line: str) -> None:
    assert _ours(line) == _shlex(line)


@pytest.mark.parametrize(
    ("line", "words"),
    [
        ('Goal 1 2 3 "a b" ICON "L"', ["Goal", "1", "2", "3", "a b", "ICON", "L"]),
        ('x""y "" \'\'', ["xy", "", ""]),
        ('"a\\"b" "a\\qb" a\\ b', ['a"b', "a\\qb", "a b"]),
    ],
)
def test_examples(line: str, words: list[str]) -> None:
    assert split_words(line) == words == shlex.split(line)


@pytest.mark.timeout(30)
@pytest.mark.parametrize("quote", ['"', "'", ""])
def test_a_4_mb_name_is_read_in_linear_time(quote: str) -> None:
    name = "n" * MEGABYTES_4
    text = f'2D-Map\nCairn: Goal 1 2 3 {quote}{name}{quote} ICON "label"\nDATA\n'
    start = time.process_time()
    arnl = parse_map(text)
    took = time.process_time() - start
    assert arnl.cairns[0].internal_name == name
    print(f"4 MB Cairn name ({quote or 'bare'}): {took:.3f} s CPU")  # shlex: over 120 s


@pytest.mark.timeout(30)
def test_a_line_of_a_million_numbers_is_refused_quickly() -> None:
    with pytest.raises(Exception, match="got more than 4"):
        parse_cairn('ForbiddenArea 0 0 0 "" ICON "f" ' + "1 " * 1_000_000)
