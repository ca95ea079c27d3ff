"""The gatekeeper in front of text to speech (`cyborg_gatekeeper_speaker`).

It forwards `/cyborg_text_to_speech/text_to_speech` to `/cyborg_text_to_speech/speak`
only from the nodes the current state lists for the `speaker` resource (or for `trollface`,
the original controller's name of it).
"""

from __future__ import annotations

from cyborg.gatekeeper import Gatekeeper
from cyborg.modules.speech import SPEAKER, SPEAKER_ALIASES
from cyborg.msgs.std_msgs import String
from cyborg.names import SPEAK, TEXT_TO_SPEECH
from cyborg.node.api import Node


def speaker_gatekeeper(node: Node) -> Gatekeeper:
    return Gatekeeper(node, SPEAKER, TEXT_TO_SPEECH, SPEAK, String, aliases=SPEAKER_ALIASES)
