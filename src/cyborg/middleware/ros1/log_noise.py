"""rospy's warning about a connection closed before its header, kept off the terminal.

When nodes start together (`cyborg ros up`), a subscriber often learns of a new
publisher twice at once (the master's `publisherUpdate` and the answer to its own
`registerSubscriber` race in rospy's threads). It connects twice, keeps one
connection and closes the other before sending its header; the publisher then logs
`Inbound TCP/IP connection failed: connection from sender terminated before
handshake header received. 0 bytes were received.` as a WARN on the terminal, once
or twice at every start, though nothing failed. The filter drops exactly that
message (0 bytes: nothing was sent) from the `rosout` logger, which writes the
terminal lines; rospy's own log file still has it, with its traceback, from the
`rospy.internal` logger. A connection that fails after sending something, or any
other warning, still shows.
"""

from __future__ import annotations

import logging

NOISE = (
    "Inbound TCP/IP connection failed: connection from sender terminated before handshake "
    "header received. 0 bytes were received."
)


class ClosedBeforeHeader(logging.Filter):
    """Drops rospy's warning about an inbound connection closed before it sent anything."""

    def filter(self, record: logging.LogRecord) -> bool:
        try:
            return not record.getMessage().startswith(NOISE)
        except Exception:  # a record whose arguments do not format: not ours to judge
            return True


def quiet_closed_before_header() -> None:
    """Install the filter on rospy's `rosout` logger (once per process)."""
    logger = logging.getLogger("rosout")
    if not any(isinstance(f, ClosedBeforeHeader) for f in logger.filters):
        logger.addFilter(ClosedBeforeHeader())
