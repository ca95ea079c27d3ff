"""The check every middleware's publisher makes before a message goes out."""

from __future__ import annotations

from cyborg.msgs.base import Message, MessageError


def check_publish(topic: str, msg_type: type[Message], msg: Message, closed: bool) -> None:
    """RuntimeError on a closed publisher, MessageError on a message of another type."""
    if closed:
        raise RuntimeError(f"publisher on {topic} is closed")
    if not isinstance(msg, msg_type):
        raise MessageError(f"{topic} carries {msg_type._type}, not {type(msg).__name__}")
