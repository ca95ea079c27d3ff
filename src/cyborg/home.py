"""Where the project keeps its databases and files: $CYBORG_HOME or a per-user folder."""

from __future__ import annotations

import os
from pathlib import Path


def home_dir(create: bool = True) -> Path:
    """The data folder: `$CYBORG_HOME`, else `$XDG_DATA_HOME/cyborg`, else ~/.local/share/cyborg."""
    env = os.environ.get("CYBORG_HOME")
    if env:
        path = Path(env).expanduser()
    else:
        base = os.environ.get("XDG_DATA_HOME") or os.path.join(Path.home(), ".local", "share")
        path = Path(base) / "cyborg"
    if create:
        path.mkdir(parents=True, exist_ok=True)
    return path
