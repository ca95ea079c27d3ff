"""A visitor who moves on while the robot offers to show the way is followed, not made to
wait: the whole embedded robot, simulated time.

"Where can I get coffee?" - "The cafeteria is about 30 metres away, to my left. Shall I
show you the way?" - and then the visitor asks for something else. The offer ends at
once without a "maybe another time", and the robot does what was asked.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.scenarios.embedded_handle import EmbeddedHandle
from tests.scenarios.visitor import greeted

OFFER = "Shall I show you the way?"
DECLINED = "maybe another time"


@pytest.fixture
def offered(tmp_path: Path) -> Iterator[EmbeddedHandle]:
    """The robot has told the way to the cafeteria and waits for a yes or no."""
    launcher, handle = greeted(tmp_path)
    with launcher:
        handle.say("where can I get coffee?")
        assert handle.wait_said("metres away", 10)
        assert handle.wait_state("navigation_talking", 1)
        handle.run_for(2.0)
        yield handle


def _said_since(handle: EmbeddedHandle, since: int) -> list[str]:
    return [u.text for u in handle.utterances[since:]]


def test_a_request_during_the_offer_is_carried_out_at_once(
    offered: EmbeddedHandle,
) -> None:
    handle = offered
    since = len(handle.utterances)
    handle.say("tell me a joke")
    assert handle.wait_state("joke", 3)
    assert handle.run_until(lambda: len(handle.utterances) > since, 3)
    told = _said_since(handle, since)
    assert not any(DECLINED in text for text in told), told
    assert not told[0].endswith("?"), told  # asked for: a joke, not "would you like one?"


def test_a_question_during_the_offer_is_answered_at_once(
    offered: EmbeddedHandle,
) -> None:
    handle = offered
    since = len(handle.utterances)
    asked = handle.now()
    handle.say("who are you?")
    assert handle.wait_said("Cyborg", 3, since=since)
    answer = next(u for u in handle.utterances[since:] if "Cyborg" in u.text)
    assert answer.state == "conversation" and answer.stamp - asked <= 2.0
    assert not any(DECLINED in text for text in _said_since(handle, since))


def test_a_murmur_is_not_an_answer_and_the_offer_still_hears_yes(
    offered: EmbeddedHandle,
) -> None:
    handle = offered
    since = len(handle.utterances)
    handle.say("hmm")
    handle.run_for(3.0)
    assert handle.state == "navigation_talking"
    assert _said_since(handle, since) == []
    handle.say("yes")
    assert handle.wait_said("At once", 3, since=since)
