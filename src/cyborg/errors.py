"""Errors meant for users: the CLI prints them as one line, never a traceback."""

from __future__ import annotations


class CyborgError(Exception):
    """A problem caused by input or environment that the user can fix."""

    exit_code = 1


class NotAvailableError(CyborgError):
    """An optional external tool (graphviz, espeak-ng, ROS, ...) is missing."""
