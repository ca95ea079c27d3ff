"""What the ROS 1 and ROS 2 services share: handlers on the loop, checked requests and answers.

A request reaches the adapter on one of the middleware's threads; the handler runs
on the node's loop (`_answer`) and must return the service's Response. A call's
request is checked before anything is sent and the answer converted after, with
the same errors on both adapters.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from cyborg.msgs.base import Message, MessageError, ServiceSpec
from cyborg.node.api import ServiceError, ServiceServer


class LoopServiceServer(ServiceServer):
    """A service whose handler runs on the node's loop; adapters add the transport."""

    def __init__(
        self, node: Any, name: str, srv_type: type[ServiceSpec], handler: Callable[[Any], Any]
    ) -> None:
        self.name = name
        self.srv_type = srv_type
        self._node = node
        self._handler = handler

    async def _answer(self, request: Message) -> Message:
        out = self._handler(request)
        if inspect.isawaitable(out):
            out = await out
        if not isinstance(out, self.srv_type.Response):
            raise ServiceError(f"handler returned {type(out).__name__}")
        return out


def check_request(name: str, srv_type: type[ServiceSpec], request: Message) -> None:
    """MessageError unless `request` is `srv_type`'s Request."""
    if not isinstance(request, srv_type.Request):
        raise MessageError(f"{name} takes {srv_type.Request._type} requests")


def read_answer(
    name: str,
    srv_type: type[ServiceSpec],
    answer: Any,
    convert: Callable[[Any, type[Message]], Any],
) -> Any:
    """The middleware's answer as `srv_type`'s Response; ServiceError if it does not fit."""
    try:
        return convert(answer, srv_type.Response)
    except MessageError as exc:
        raise ServiceError(f"service {name} returned a malformed answer: {exc}") from exc
