"""cyborg's DDS participant profile: which variable names it for which distribution, and
that a user's own profile wins. (That a crashed process's goal is LOST within seconds
with it, not after Fast DDS's 20 s lease: the `server_dies` promise, tests/conformance.)"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from cyborg.middleware.ros2.env.dds import profile_file, with_participant_profile
from cyborg.middleware.ros2.env.distro import ENV_VAR

OURS = str(profile_file())


def test_each_distribution_gets_the_variable_its_fast_dds_reads() -> None:
    assert with_participant_profile({}, "jazzy") == {"FASTRTPS_DEFAULT_PROFILES_FILE": OURS}
    assert with_participant_profile({}, "kilted") == {"FASTDDS_DEFAULT_PROFILES_FILE": OURS}
    chosen = with_participant_profile({ENV_VAR: "kilted"})
    assert chosen == {ENV_VAR: "kilted", "FASTDDS_DEFAULT_PROFILES_FILE": OURS}


def test_a_profile_of_the_users_is_kept() -> None:
    for name in ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        env = {name: "/robot/dds.xml"}
        assert with_participant_profile(env, "jazzy") == env
        assert with_participant_profile(env, "kilted") == env


def test_ours_set_for_another_distribution_is_set_again() -> None:
    jazzy = with_participant_profile({}, "jazzy")
    assert with_participant_profile(jazzy, "kilted") == {"FASTDDS_DEFAULT_PROFILES_FILE": OURS}


def test_the_profile_is_the_default_participant_with_a_short_lease() -> None:
    root = ET.parse(profile_file()).getroot()
    (participant,) = root.iter("{http://www.eprosima.com}participant")
    assert participant.get("is_default_profile") == "true"
    config = participant.find(".//{http://www.eprosima.com}discovery_config")
    assert config is not None
    seconds = {
        child.tag.split("}")[1]: int(child.findtext("{http://www.eprosima.com}sec") or 0)
        for child in config
    }
    assert seconds == {"leaseDuration": 4, "leaseAnnouncement": 1}
