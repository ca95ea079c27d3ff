"""Places said as a person says them: articles and agreement in navigation's sentences."""

from __future__ import annotations

import pytest

from cyborg.navigation.speech import fill


@pytest.mark.parametrize(
    ("text", "place", "said"),
    [
        ("Here we are, this is LOCATION.", "cafeteria", "Here we are, this is the cafeteria."),
        ("Here we are, this is LOCATION.", "el6", "Here we are, this is el6."),
        ("Here we are, this is LOCATION.", "entrance 2", "Here we are, this is entrance 2."),
        ("I think the LOCATION is nice.", "el6", "I think el6 is nice."),
        ("I think the LOCATION is nice.", "waiting area", "I think the waiting area is nice."),
        (
            "What is this place? A LOCATION you say?",
            "entrance",
            "What is this place? An entrance you say?",
        ),
        (
            "What is this place? A LOCATION you say?",
            "cafeteria",
            "What is this place? A cafeteria you say?",
        ),
        (
            "What is this place? A LOCATION you say?",
            "entrance 2",
            "What is this place? Entrance 2 you say?",
        ),
        ("The LOCATION is boring.", "el5", "El5 is boring."),
        ("The LOCATION is boring.", "Glassgarden", "Glassgarden is boring."),
        ("LOCATION, at last.", "home", "Home, at last."),
        ("I hate the LOCATION.", None, "I hate that place."),
        ("Why? It was programmed to.", "cafeteria", "Why? It was programmed to."),
    ],
)
def test_the_place_is_said_with_the_right_article(text: str, place: str | None, said: str) -> None:
    assert fill(text, place) == said
