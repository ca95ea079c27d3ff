"""The node API's promises (tests/conformance/promises.py) on the embedded middleware."""

from __future__ import annotations

import pytest

from cyborg.middleware.embedded import EmbeddedSystem
from tests.conformance.peer import NodePeer
from tests.conformance.promises import PROMISES, Host, expected


@pytest.mark.parametrize("name", [expected("embedded", name) for name in PROMISES])
def test_the_embedded_middleware_keeps_the_promise(system: EmbeddedSystem, name: str) -> None:
    host = Host(system, system.node, lambda peer: NodePeer(system.node(peer)))
    PROMISES[name](host, system.node("cyborg_conformance"))
