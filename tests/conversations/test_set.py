"""The labelled conversations: enough of them, well formed, and split once for good."""

from __future__ import annotations

import collections
import hashlib
from pathlib import Path

import pytest

from cyborg.bench.conversation_set import (
    CONVERSATIONS,
    SPLIT_FILE,
    half,
    read_all,
    read_file,
    read_split,
)
from cyborg.errors import CyborgError
from cyborg.navigation.database import NavigationDatabase

SPLIT_ROWS_SHA256 = "2838494a62efee62d70b222e2ac2e41d1ea3176f6f25850e413ddf9a4662c42f"
"""split.tsv's rows as made once: changing them (re-splitting after looking at the test
half) fails; its comment lines may be reworded."""


def test_at_least_150_multi_sentence_conversations() -> None:
    conversations = read_all()
    assert len(conversations) >= 150
    short = [c.id for c in conversations if len(c.spoken) < 2]
    assert not short, f"a visitor says one line only in {short}"


def test_the_split_is_the_one_made_once() -> None:
    lines = (CONVERSATIONS / SPLIT_FILE).read_bytes().splitlines(keepends=True)
    rows = b"".join(line for line in lines if not line.startswith(b"#"))
    assert rows.count(b"\n") >= 150
    assert hashlib.sha256(rows).hexdigest() == SPLIT_ROWS_SHA256


def test_every_conversation_is_in_exactly_one_half_and_the_halves_are_even() -> None:
    conversations = read_all()
    split = read_split()
    assert set(split) == {c.id for c in conversations}
    dev, test = half("dev"), half("test")
    assert not {c.id for c in dev} & {c.id for c in test}
    assert len(dev) + len(test) == len(conversations)
    by_topic = collections.Counter((c.topic, split[c.id]) for c in conversations)
    for topic in {c.topic for c in conversations}:
        assert abs(by_topic[topic, "dev"] - by_topic[topic, "test"]) <= 1, topic


def test_every_place_expected_is_in_a_fresh_places_database(tmp_path: Path) -> None:
    names = {p.name for p in NavigationDatabase(tmp_path / "navigation.db").locations()}
    wanted = set()
    for conversation in read_all():
        for line in conversation.spoken:
            wanted |= {line.expect[k] for k in ("names", "direction") if k in line.expect}
        wanted |= {
            v
            for k, v in conversation.outcome.items()
            if k in ("reaches", "ends_at", "never_reaches")
        }
    assert wanted <= names, wanted - names


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "topic: t\nconversations:\n  - id: a\n    lines: [{say: hi, nmes: el6}]\n",
            "unknown expectation nmes",
        ),
        ("topic: t\nconversations:\n  - id: a\n    lines: [{say: yes}]\n", "quote yes/no"),
        ("topic: t\nconversations:\n  - id: a\n    lines: [/wait 2]\n", "says nothing"),
        (
            "topic: t\nconversations:\n  - id: a\n    lines: [hi]\n    outcome: {reach: el6}\n",
            "unknown outcome reach",
        ),
        ("topic: t\nconversations: [\n", "cannot read"),
    ],
)
def test_a_mistake_in_a_file_is_one_clear_error(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(CyborgError, match=message) as caught:
        read_file(path)
    assert "bad.yaml" in str(caught.value)
