"""The checks of `cyborg doctor`, one function per optional part.

Each looks without changing anything (no install, no venv made, no master started) and
answers with a `Check`: whether the part is there, what was found, and, where it is
missing, the one command that installs it (Debian's packages: the project's target).
"""

from __future__ import annotations

import glob
import importlib.util
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROS1_PACKAGES = (
    "python3-rospy python3-actionlib python3-rosmaster python3-genpy python3-genmsg "
    "ros-std-msgs ros-actionlib-msgs python3-roslaunch python3-rostopic python3-rosmsg "
    "python3-move-base-msgs python3-geometry-msgs python3-nav-msgs python3-std-srvs"
)
"""What `.ci/run` installs for ROS 1 (docs/ros.md)."""
DEBIAN_PYTHON = "/usr/bin/python3"
CHROMIUM = "/usr/bin/chromium"
"""Where Debian puts it (what the dashboard's tests and benchmark use when it is not on PATH)."""
PLAYERS = ("paplay", "aplay", "ffplay")
"""The programs the music module plays a clip with (cyborg.modules.music)."""


@dataclass(frozen=True, slots=True)
class Check:
    part: str
    ok: bool
    detail: str
    fix: str = ""
    """The one command that installs the part (empty when it is there)."""

    def line(self) -> str:
        mark = "ok     " if self.ok else "missing"
        text = f"{mark} {self.part:<13} {self.detail}"
        return f"{text}; install: {self.fix}" if self.fix else text


def _which(name: str) -> str | None:
    return shutil.which(name)


def _importable(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def _imports_in(python: str, module: str, timeout: float = 60.0) -> bool:
    try:
        result = subprocess.run(
            [python, "-c", f"import {module}"],
            capture_output=True,
            timeout=timeout,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return False
    return result.returncode == 0


def check_ros1() -> Check:
    part = "ROS 1"
    missing = [m for m in ("rospy", "actionlib", "rosmaster") if not _importable(m)]
    if not missing:
        return Check(part, True, "rospy, actionlib and rosmaster import in this Python")
    in_venv = os.path.realpath(sys.prefix) != os.path.realpath(sys.base_prefix)
    if in_venv and os.path.exists(DEBIAN_PYTHON) and _imports_in(DEBIAN_PYTHON, "rospy"):
        fix = (
            f"{DEBIAN_PYTHON} -m venv --system-site-packages --clear {sys.prefix}, then "
            "install cyborg into it again (scripts/setup.sh does both)"
        )
        return Check(
            part,
            False,
            f"installed for {DEBIAN_PYTHON}, but this venv ({sys.prefix}) does not see "
            "the system's packages",
            fix,
        )
    return Check(
        part,
        False,
        f"not installed ({', '.join(missing)} missing)",
        f"sudo apt-get install {ROS1_PACKAGES}",
    )


def check_ros2() -> list[Check]:
    """One line per ROS 2 distribution: whether its env is set up (rclpy imports there)."""
    try:  # imported here: the ROS 2 environment's module is optional
        ros2env = importlib.import_module("cyborg.middleware.ros2.env")
        distros = importlib.import_module("cyborg.middleware.ros2.env.distro")
    except ImportError:
        return [Check("ROS 2", False, "not set up", "cyborg ros2 setup")]
    checks = []
    explicit = os.environ.get("CYBORG_ROS2_ENV")
    chosen = distros.selected()
    for distro in distros.DISTROS.values():
        if explicit and distro is not chosen:
            continue  # $CYBORG_ROS2_ENV is one env, of one distribution
        checks.append(_check_ros2_env(ros2env, distro, distro is chosen))
    return checks


def _check_ros2_env(ros2env: Any, distro: Any, chosen: bool) -> Check:
    part = f"ROS 2 {distro.title}" + (" (chosen)" if chosen else "")
    fix = f"cyborg ros2 setup --distro {distro.name}"
    try:
        where = Path(ros2env.venv_dir(distro))
    except Exception as exc:  # a bad $CYBORG_ROS2_ENV must not stop the doctor
        return Check(part, False, f"not set up ({exc})", fix)
    python = where / "bin" / "python"
    if not python.exists():
        return Check(part, False, f"not set up (no venv at {where})", fix)
    if not _imports_in(str(python), "rclpy"):
        return Check(part, False, f"not set up (rclpy does not import in {where})", fix)
    return Check(part, True, f"rclpy imports in {where} (supported until {distro.end_of_life})")


def check_graphviz() -> Check:
    dot = _which("dot")
    if dot:
        return Check("graphviz", True, f"{dot} (cyborg graph, the dashboard's graph)")
    return Check(
        "graphviz", False, "no `dot` program (cyborg graph)", "sudo apt-get install graphviz"
    )


def check_espeak() -> Check:
    espeak = _which("espeak-ng")
    if espeak:
        return Check("espeak-ng", True, f"{espeak} (speech on wall time)")
    return Check(
        "espeak-ng",
        False,
        "not installed: the robot speaks without sound",
        "sudo apt-get install espeak-ng",
    )


def check_audio() -> Check:
    from cyborg.modules.voices import has_sound_device

    players = [p for p in PLAYERS if _which(p)]
    if not has_sound_device():
        cards = glob.glob("/dev/snd/pcmC*p")
        return Check(
            "audio device",
            False,
            f"no sound device or sound server found ({len(cards)} playback devices): "
            "speech and music run silently",
            "sudo apt-get install pipewire-audio alsa-utils",
        )
    if not players:
        return Check(
            "audio device",
            False,
            "a sound device, but no player for music (paplay, aplay or ffplay)",
            "sudo apt-get install alsa-utils",
        )
    return Check("audio device", True, f"a sound device; music plays with {players[0]}")


def check_voice() -> Check:
    """Hearing: pocketsphinx (recognition) and a microphone through PortAudio."""
    if not _importable("pocketsphinx"):
        return Check(
            "hearing",
            False,
            "pocketsphinx is not installed: cyborg listen and demo --listen cannot hear",
            "pip install 'cyborg[voice]'",
        )
    from cyborg.errors import CyborgError
    from cyborg.voice.sources import default_input

    try:
        device = default_input()
    except CyborgError as exc:
        fix = "sudo apt-get install libportaudio2" if "PortAudio" in str(exc) else ""
        ok = not fix  # no microphone on this machine is no missing install: files still work
        return Check("hearing", ok, f"pocketsphinx; {exc} (recordings work)", fix)
    return Check("hearing", True, f"pocketsphinx; the microphone {device!r}")


def check_chromium() -> Check:
    found = _which("chromium") or (CHROMIUM if os.path.exists(CHROMIUM) else None)
    if found:
        return Check("Chromium", True, f"{found} (the dashboard's browser tests and benchmark)")
    return Check(
        "Chromium",
        False,
        "not installed (only the dashboard's browser tests and benchmark need it)",
        "sudo apt-get install chromium",
    )


CHECKS: tuple[Callable[[], Check | list[Check]], ...] = (
    check_ros1,
    check_ros2,
    check_graphviz,
    check_espeak,
    check_audio,
    check_voice,
    check_chromium,
)


def run_all() -> list[Check]:
    results = []
    for check in CHECKS:
        try:
            found = check()
            results.extend(found if isinstance(found, list) else [found])
        except Exception as exc:  # a check that breaks is one line, not a traceback
            name = check.__name__.removeprefix("check_")
            results.append(Check(name, False, f"could not be checked: {exc}"))
    return results
