"""How soon a crashed process leaves the ROS 2 graph: the DDS participant's lease.

A process that dies without a word (SIGKILL, a segfault, the power) stays in the other
participants' graphs until its lease runs out: Fast DDS's default is 20 s, so the
controller would keep the robot in a crashed module's state for 22 s (the lease, then
the action client's 2 s without the server). cyborg's ROS 2 processes announce
themselves every second with a 4 s lease instead (`fastdds_profile.xml`, Fast DDS being
the default middleware of Jazzy and Kilted): a crash is noticed within about 4 s, and a
busy process has four announcements to miss before it is taken for dead. A profile file
the user names is kept as it is; another RMW (Cyclone DDS, Zenoh) keeps its own lease.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from cyborg.middleware.ros2.env.distro import ENV_VAR, by_name, selected

PROFILE_VARS = ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE")
"""Where a user names a profile of their own (either name: Fast DDS 3 reads both)."""


def profile_file() -> Path:
    """cyborg's Fast DDS participant profile (the short lease)."""
    return Path(str(resources.files("cyborg") / "data" / "ros2" / "fastdds_profile.xml"))


def with_participant_profile(env: dict[str, str], distro: str | None = None) -> dict[str, str]:
    """`env` naming cyborg's participant profile in the variable the Fast DDS of `distro`
    reads (default: the one `env` chooses, else the selected one), unless it names one of
    the user's."""
    ours = str(profile_file())
    # ours, set for another distribution's process up the tree, is set again for this one
    env = {k: v for k, v in env.items() if not (k in PROFILE_VARS and v == ours)}
    if any(env.get(name) for name in PROFILE_VARS):
        return env
    name = distro or env.get(ENV_VAR) or selected().name
    return {**env, by_name(name).profiles_var: ours}
