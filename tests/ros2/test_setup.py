"""`cyborg ros2 setup`: the cache (a package is rebuilt only when its definition changes),
`--check`, and one line per missing piece."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from cyborg.middleware.ros2 import env as ros2env
from cyborg.middleware.ros2.env.distro import ENV_VAR as DISTRO_VAR
from tests.ros2.conftest import Ros2Env

PROBE = "cyborg_probe_msgs"
PACKAGE_XML = """<?xml version="1.0"?>
<package format="3">
  <name>cyborg_probe_msgs</name><version>0.0.0</version><description>test</description>
  <maintainer email="t@example.org">t</maintainer><license>MIT</license>
  <member_of_group>rosidl_interface_packages</member_of_group>
</package>
"""


def _probe_fields(ros2_env: Ros2Env) -> str:
    done = ros2_env.run(
        "from cyborg_probe_msgs.msg import Probe; from rclpy.serialization import "
        "serialize_message as s, deserialize_message as d; m = Probe(value=7); "
        "assert d(s(m), Probe) == m; print(sorted(Probe.get_fields_and_field_types()))"
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_a_package_is_built_once_and_rebuilt_when_its_definition_changes(
    ros2_env: Ros2Env, tmp_path: Path
) -> None:
    interfaces = tmp_path / "interfaces"
    (interfaces / PROBE / "msg").mkdir(parents=True)
    (interfaces / PROBE / "package.xml").write_text(PACKAGE_XML)
    definition = interfaces / PROBE / "msg" / "Probe.msg"
    definition.write_text("int32 value\n")
    extension = ros2_env.venv / "lib"  # placeholder, set after the first build
    try:
        first = ros2env.ensure(interfaces=interfaces)
        assert first.built == [PROBE]
        assert _probe_fields(ros2_env) == "['value']"
        extension = next(ros2_env.venv.glob(f"lib/python3.*/site-packages/{PROBE}/*.so"))
        built_at = extension.stat().st_mtime_ns

        again = ros2env.ensure(interfaces=interfaces)
        assert (again.built, again.current) == ([], [PROBE])
        assert extension.stat().st_mtime_ns == built_at  # not rebuilt
        assert ros2env.status(interfaces=interfaces)[0]

        definition.write_text("int32 value\nstring name\n")
        ready, detail = ros2env.status(interfaces=interfaces)
        assert not ready and PROBE in detail
        changed = ros2env.ensure(interfaces=interfaces)
        assert changed.built == [PROBE]
        assert _probe_fields(ros2_env) == "['name', 'value']"
        # the shipped packages were left alone
        assert ros2env.status()[0]
    finally:
        if (ros2_env.venv / "share" / PROBE).exists():
            ros2env.remove_package(PROBE)


def _cyborg(*args: str, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cyborg.cli.main", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )


def _without_distro(**more: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != DISTRO_VAR}
    return {**env, **more}


def test_check_says_what_is_missing_and_exits_1(tmp_path: Path) -> None:
    env = _without_distro(CYBORG_ROS2_ENV=str(tmp_path / "none"))
    done = _cyborg("ros2", "setup", "--check", env=env)
    assert done.returncode == 1
    assert done.stdout.strip() == (
        f"no ROS 2 Jazzy env at {tmp_path / 'none'} (run: cyborg ros2 setup --distro jazzy)"
    )
    done = _cyborg("ros2", "setup", "--check", "--distro", "kilted", env=env)
    assert done.stdout.strip() == (
        f"no ROS 2 Kilted env at {tmp_path / 'none'} (run: cyborg ros2 setup --distro kilted)"
    )


def test_the_default_env_is_one_per_distribution(tmp_path: Path) -> None:
    env = _without_distro(XDG_CACHE_HOME=str(tmp_path))
    env.pop("CYBORG_ROS2_ENV", None)
    for distro in ("jazzy", "kilted"):
        done = _cyborg("ros2", "setup", "--check", "--distro", distro, env=env)
        assert str(tmp_path / "cyborg" / f"ros2-{distro}") in done.stdout
    done = _cyborg("ros2", "setup", "--check", env=env)
    assert str(tmp_path / "cyborg" / "ros2-jazzy") in done.stdout


def test_an_env_keeps_the_distribution_it_was_made_of(tmp_path: Path) -> None:
    env_dir = tmp_path / "env"
    env_dir.mkdir()
    (env_dir / ".cyborg-distro").write_text("kilted\n")
    done = _cyborg("ros2", "setup", "--check", env=_without_distro(CYBORG_ROS2_ENV=str(env_dir)))
    assert "ROS 2 Kilted" in done.stdout and "--distro kilted" in done.stdout


def test_no_compiler_is_one_line_each_and_nothing_is_made(tmp_path: Path) -> None:
    empty = tmp_path / "bin"
    empty.mkdir()
    env = {**os.environ, "CYBORG_ROS2_ENV": str(tmp_path / "env"), "PATH": str(empty)}
    done = _cyborg("ros2", "setup", env=env)
    assert done.returncode == 1
    assert done.stderr.splitlines() == [
        "cyborg: error: no C/C++ compiler: gcc not found (apt-get install gcc)",
        "cyborg: error: no C/C++ compiler: g++ not found (apt-get install g++)",
    ]
    assert not (tmp_path / "env").exists()


def test_no_wheels_in_reach_is_one_line(tmp_path: Path) -> None:
    # pip sees no index and an empty wheel folder: as with no registry in reach
    (tmp_path / "wheels").mkdir()
    env = _without_distro(
        CYBORG_ROS2_ENV=str(tmp_path / "env"),
        PIP_NO_INDEX="1",
        PIP_FIND_LINKS=str(tmp_path / "wheels"),
    )
    done = _cyborg("ros2", "setup", env=env)
    assert done.returncode == 1, done.stderr
    errors = [line for line in done.stderr.splitlines() if line.startswith("cyborg: error:")]
    assert len(errors) == 1, done.stderr
    assert errors[0].startswith(
        "cyborg: error: cannot install the ROS 2 Jazzy wheels from the package index: "
    )
    assert "ros-jazzy-rclpy" in errors[0]
    assert "Traceback" not in done.stderr


def test_a_second_setup_waits_for_the_first(ros2_env: Ros2Env) -> None:
    import fcntl

    lock_path = ros2_env.venv.with_name(ros2_env.venv.name + ".lock")
    env = {**os.environ, "CYBORG_ROS2_ENV": str(ros2_env.venv)}
    with open(lock_path, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # as a setup in progress holds it
        proc = subprocess.Popen(
            [sys.executable, "-m", "cyborg.cli.main", "ros2", "setup"],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            assert proc.stderr is not None
            assert proc.stderr.readline().startswith("waiting for another setup of ")
            assert proc.poll() is None
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
        out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 0
    assert "built nothing (all current)" in out


def test_the_wheel_ships_the_interface_definitions(tmp_path: Path) -> None:
    import shutil
    import zipfile

    repo = Path(__file__).resolve().parents[2]
    source = tmp_path / "src-copy"  # a copy: the build leaves build/ and egg-info behind
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(repo / name, source / name)
    shutil.copytree(repo / "src", source / "src", ignore=shutil.ignore_patterns("*.egg-info"))
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(tmp_path / "dist"),
            str(source),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    (wheel,) = (tmp_path / "dist").glob("cyborg-*.whl")
    shipped = {n for n in zipfile.ZipFile(wheel).namelist() if n.startswith("cyborg/data/ros2/")}
    expected = {
        "cyborg/data/ros2/" + p.relative_to(ros2env.interfaces_dir()).as_posix()
        for p in ros2env.interfaces_dir().rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    }
    assert "cyborg/data/ros2/nav2_msgs/action/NavigateToPose.action" in expected
    assert shipped == expected


def test_a_ros2_process_imports_the_cyborg_that_started_it(
    ros2_env: Ros2Env, tmp_path: Path
) -> None:
    """Two checkouts share one env, and its `.pth` names the site of the last one that ran
    setup: a process started by the other must still run the other's code (and one whose
    checkout is gone must not fail with "No module named 'cyborg'")."""
    other = tmp_path / "other-site"
    (other / "cyborg").mkdir(parents=True)
    (other / "cyborg" / "__init__.py").write_text("WHERE = 'the other checkout'\n")
    where = "import cyborg; print(getattr(cyborg, 'WHERE', cyborg.__file__))"
    started_here = ros2_env.run(where)
    assert started_here.returncode == 0, started_here.stderr
    assert started_here.stdout.strip() == str(Path(ros2env.__file__).parents[3] / "__init__.py")
    env = ros2env.process_env()
    env[ros2env.build.MAIN_SITE_VAR] = str(other)
    started_there = ros2_env.run(where, env=env)
    assert started_there.returncode == 0, started_there.stderr
    assert started_there.stdout.strip() == "the other checkout"
