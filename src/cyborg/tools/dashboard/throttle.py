"""Wrong token guesses are throttled per peer: a burst, then one check per half second.

A wrong token (query, Bearer, cookie, or a websocket's secret) takes one from
its peer's bucket (`peer_key`: loopback is one peer, IPv6 a /64), which holds
`burst` and refills `rate` a real second. Once it is empty, every token check
from that peer, right or wrong, waits its turn (`reserve` says how long, in
wall time: never the simulated clock), so guessing runs at `rate` a second
at most while the operator's right token still gets in, late. A peer that
would wait over `max_wait` is answered 429 without its token being compared.
"""

from __future__ import annotations

import asyncio
import contextlib
import ipaddress
import threading
import time
from collections.abc import Callable

BURST = 10
RATE = 2.0
"""Wrong guesses a real second, per peer, once the burst is spent."""
MAX_WAIT = 5.0
MAX_PEERS = 4096
"""Peers remembered at once; past it the stalest is forgotten (memory stays bounded)."""


def peer_key(client: tuple[str, int] | None) -> str:
    """Who a limit counts: loopback is one peer, IPv6 a /64, IPv4 one address (an attacker
    owns every address of 127/8, or of its /64)."""
    if client is None:
        return "unknown"
    try:
        address = ipaddress.ip_address(client[0])
    except ValueError:
        return client[0]
    if address.is_loopback:
        return "loopback"
    if isinstance(address, ipaddress.IPv6Address):
        if address.ipv4_mapped is not None:
            return str(address.ipv4_mapped)
        return str(ipaddress.ip_network(f"{address}/64", strict=False))
    return str(address)


class GuessThrottle:
    """A token bucket of wrong guesses per peer, in real time (see the module docstring)."""

    def __init__(self, burst: int = BURST, rate: float = RATE, max_wait: float = MAX_WAIT) -> None:
        self.burst = burst
        self.rate = rate
        self.max_wait = max_wait
        self._levels: dict[str, tuple[float, float]] = {}
        """peer -> (bucket level, when it was that), most recently used last."""
        self._lock = threading.Lock()

    def _level(self, peer: str, now: float) -> float:
        level, then = self._levels.pop(peer, (float(self.burst), now))
        return min(float(self.burst), level + (now - then) * self.rate)

    def _store(self, peer: str, level: float, now: float) -> None:
        self._levels[peer] = (level, now)
        while len(self._levels) > MAX_PEERS:
            del self._levels[next(iter(self._levels))]

    def reserve(self, peer: str) -> float | None:
        """Real seconds this peer's token check must wait (0: now), or None when it would
        wait over `max_wait` (refuse it). A wait holds the peer's next turn."""
        now = time.monotonic()
        with self._lock:
            level = self._level(peer, now)
            if level >= 1:
                self._store(peer, level, now)
                return 0.0
            wait = (1 - level) / self.rate
            if wait > self.max_wait:
                self._store(peer, level, now)
                return None
            self._store(peer, level - 1, now)
            return wait

    def settled(self, peer: str, right: bool, waited: bool) -> None:
        """The check's outcome: a wrong guess costs one; a check that waited its turn has
        paid already, and gives it back when it was right."""
        now = time.monotonic()
        with self._lock:
            level = self._level(peer, now)
            if not right and not waited:
                level -= 1
            elif right and waited:
                level += 1
            self._store(peer, level, now)

    async def checked(self, peer: str, compare: Callable[[], bool]) -> bool | None:
        """`compare()` (the token check) in this peer's turn: its result, or None when the
        peer is refused for now (it would wait over `max_wait`)."""
        wait = self.reserve(peer)
        if wait is None:
            return None
        if wait > 0:
            await wall_sleep(wait)
        right = compare()
        self.settled(peer, right, wait > 0)
        return right


async def wall_sleep(seconds: float) -> None:
    """Sleep `seconds` of real time on any loop (a simulated one's `sleep` is simulated)."""
    loop = asyncio.get_running_loop()
    done: asyncio.Future[None] = loop.create_future()

    def resolve() -> None:
        if not done.done():
            done.set_result(None)

    def wake() -> None:
        with contextlib.suppress(RuntimeError):  # the loop closed meanwhile
            loop.call_soon_threadsafe(resolve)

    timer = threading.Timer(seconds, wake)
    timer.daemon = True
    timer.start()
    try:
        await done
    finally:
        timer.cancel()
