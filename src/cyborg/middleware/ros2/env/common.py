"""What the env builder and the interface compiler share."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from cyborg.errors import CyborgError

STAMP = "cyborg-build.json"


_INTERFACE_SUFFIXES = (".msg", ".srv", ".action", ".idl")


class Ros2SetupError(CyborgError):
    """The ROS 2 env cannot be made: one line per missing piece."""

    def __init__(self, problems: Sequence[str]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


def _site_packages(env: Path) -> Path:
    return (
        env / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / ("site-packages")
    )


def _run(
    cmd: Sequence[str], *, env: dict[str, str] | None = None, cwd: Path | None = None
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(list(cmd), env=env, cwd=cwd, capture_output=True, text=True, check=False)


def _last_line(text: str) -> str:
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1] if lines else "(no output)"


def _interface_files(package_dir: Path) -> list[Path]:
    return sorted(
        p for p in package_dir.rglob("*") if p.is_file() and p.suffix in _INTERFACE_SUFFIXES
    )


def _stamp_path(env: Path, name: str) -> Path:
    return env / "share" / name / STAMP


def _read_stamp(env: Path, name: str) -> dict[str, object] | None:
    try:
        data = json.loads(_stamp_path(env, name).read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _extension(env: Path, name: str) -> Path:
    return _site_packages(env) / name / f"{name}_s__rosidl_typesupport_c.so"
