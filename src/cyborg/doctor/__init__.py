"""`cyborg doctor`: which optional parts this machine has, and how to get the missing ones.

One function per part in `checks`; each returns a `Check` and never raises or changes
anything, so the doctor always finishes and always exits 0.
"""

from cyborg.doctor.checks import CHECKS, Check, run_all

__all__ = ["CHECKS", "Check", "run_all"]
