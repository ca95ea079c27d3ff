"""Pause the cyclic garbage collector while a large structure is built.

Building a 1,000-state behaviour and its statechart allocates a few hundred
thousand objects, none of them garbage; Python's collector still walks the
growing heap again and again while they are made. Paused, the build of the
benchmark behaviour takes about half the time (0.5 s instead of 0.7-1.4 s on
the 2-core VM); the collector runs as usual afterwards.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator


@contextlib.contextmanager
def paused_gc() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
