"""What a launched system is made of: files, seed and per-module options."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from cyborg.home import home_dir

if TYPE_CHECKING:
    from cyborg.behaviour.model import Behaviour


def default_map_path() -> Path:
    return Path(__file__).resolve().parent.parent / "data" / "maps" / "glassgarden.map"


@dataclass
class SystemConfig:
    """Everything the modules of one system need to start."""

    home: Path = field(default_factory=home_dir)
    behaviour_path: Path | None = None
    """None: the default behaviour (cyborg.behaviour.loader.default_behaviour_path)."""
    fragments: tuple[Path, ...] = ()
    """Behaviour fragments read as if the behaviour included them (`--add FILE`)."""
    map_path: Path = field(default_factory=default_map_path)
    seed: int = 0
    options: dict[str, dict[str, Any]] = field(default_factory=dict)
    """Per-module keyword options, by module name (e.g. {'motivator': {'period': 2.0}})."""
    profile: str = "default"
    """The names the modules answer to (cyborg.launch.profiles): its behaviour file when
    behaviour_path is None, and its module options under those of `options`."""

    def load_behaviour(self) -> Behaviour:
        """The behaviour of this system, with its added fragments (validated)."""
        from cyborg.behaviour.loader import load_behaviour
        from cyborg.launch.profiles import get_profile

        path = self.behaviour_path or get_profile(self.profile).behaviour_path()
        return load_behaviour(path, self.fragments)

    def module_options(self, module: str) -> dict[str, Any]:
        from cyborg.launch.profiles import get_profile

        return {
            **get_profile(self.profile).options.get(module, {}),
            **self.options.get(module, {}),
        }
