"""What a failed scenario run over processes says: its failed checks by name and the end
of its log, as one string (pytest prints a string whole, where it cuts a tuple's repr)."""

from __future__ import annotations

from typing import Any


def why(result: dict[str, Any], stderr: str, tail: int = 3000) -> str:
    failed = [c.get("name", c) for c in result.get("checks", []) if not c.get("passed")]
    return (
        f"failed checks: {failed}; found: {result.get('found')}\n"
        f"stderr (last {tail} characters):\n{stderr[-tail:]}"
    )
