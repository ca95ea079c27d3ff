"""Where the project keeps its databases and files: $CYBORG_HOME or a per-user folder."""

from __future__ import annotations

import os
from pathlib import Path

from cyborg.errors import CyborgError


def home_dir(create: bool = True) -> Path:
    """The data folder: `$CYBORG_HOME`, else `$XDG_DATA_HOME/cyborg`, else ~/.local/share/cyborg."""
    env = os.environ.get("CYBORG_HOME")
    if env:
        path = Path(env).expanduser()
    else:
        base = os.environ.get("XDG_DATA_HOME") or os.path.join(Path.home(), ".local", "share")
        path = Path(base) / "cyborg"
    if create:
        source = "CYBORG_HOME (or --home)" if env else "the data folder"
        try:
            path.mkdir(parents=True, exist_ok=True)
        except FileExistsError as exc:
            raise CyborgError(f"{source} {path} is a file, not a folder") from exc
        except NotADirectoryError as exc:
            raise CyborgError(f"{source} {path}: a part of this path is a file") from exc
        except OSError as exc:
            raise CyborgError(f"cannot create {source} {path}: {exc.strerror or exc}") from exc
    return path
