"""Make the ROS 2 venv and build the project's interface packages into it.

Steps (each skipped when already done):

1. a venv from the running cyborg's base interpreter, without system site packages;
2. the wheels of the chosen ROS 2 distribution (`distro.selected()`: Jazzy unless told
   otherwise) installed into it with pip;
3. a `.pth` that adds the running cyborg's site directories after the venv's own, so that
   `import cyborg` works there and the ROS 2 packages win every name clash;
4. per interface package (under `interfaces_dir()`): built by `interfaces.build_package`
   unless its stamp is current. The stamp holds a hash of the package's files, the
   generator wheels' versions and the source of `interfaces.py` (the build steps), so only a
   changed package is rebuilt.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
import shutil
import site
import sys
import sysconfig
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from cyborg.middleware.ros2.env import interfaces as _interfaces_module
from cyborg.middleware.ros2.env.common import (
    Ros2SetupError,
    _extension,
    _interface_files,
    _last_line,
    _read_stamp,
    _run,
    _site_packages,
)
from cyborg.middleware.ros2.env.dds import with_participant_profile
from cyborg.middleware.ros2.env.distro import DISTRO_FILE, Distro, selected
from cyborg.middleware.ros2.env.interfaces import _remove_package, build_package
from cyborg.middleware.ros2.env.sourced import Install, overlay_dir, provided, sourced
from cyborg.middleware.ros2.env.sourced import process_env as sourced_process_env

INTERFACE_PACKAGES: tuple[str, ...] = ("cyborg_controller", "nav2_msgs")
MAIN_ENV_PTH = "zzz_cyborg_main_env.pth"


@dataclass
class SetupReport:
    """What `ensure()` did: venv made, wheels installed, packages built or current."""

    venv: Path
    """The env made, or on a sourced install the overlay the interfaces went to."""
    distro: str = ""
    sourced: bool = False
    """True: the user's sourced ROS 2 install was used, no venv made."""
    provided: list[str] = field(default_factory=list)
    """Interface packages the sourced install or workspace already has (not built)."""
    created: bool = False
    installed: bool = False
    built: list[str] = field(default_factory=list)
    current: list[str] = field(default_factory=list)
    seconds: float = 0.0


# --- where things are ---------------------------------------------------------------------


def venv_dir(distro: Distro | None = None) -> Path:
    """The ROS 2 env: `$CYBORG_ROS2_ENV`, else `$XDG_CACHE_HOME/cyborg/ros2-<distro>`, else
    `~/.cache/cyborg/ros2-<distro>`: one cached env per distribution (`distro`, default the
    selected one)."""
    explicit = os.environ.get("CYBORG_ROS2_ENV")
    if explicit:
        return Path(explicit).expanduser().absolute()
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    name = (distro or selected()).name
    return Path(cache).expanduser().absolute() / "cyborg" / f"ros2-{name}"


def python(env: Path | None = None) -> Path:
    """The ROS 2 env's interpreter (start a process of the system on ROS 2 with it); on a
    sourced install, the interpreter cyborg runs with."""
    if env is None and sourced() is not None:
        return Path(sys.executable)
    return (env or venv_dir()) / "bin" / "python"


def process_env(base: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment for a process started with `python()`: `base` (default: this
    process's) without PYTHONPATH and PYTHONHOME, which would put another Python tree (a
    ROS 1 install's, typically) ahead of the ROS 2 packages. On a sourced install: the
    user's environment, the overlay first (`sourced.process_env`). Either way with cyborg's
    DDS participant profile (`dds`: a crashed process leaves the graph within seconds)."""
    env = dict(os.environ if base is None else base)
    install = sourced()
    if install is not None:
        return with_participant_profile(sourced_process_env(install, env), install.distro)
    for name in ("PYTHONPATH", "PYTHONHOME"):
        env.pop(name, None)
    if MAIN_SITE_VAR not in env and not _is_ros2_env(Path(sys.prefix)):
        env[MAIN_SITE_VAR] = os.pathsep.join(_main_site_dirs())
    return with_participant_profile(env)


MAIN_SITE_VAR = "CYBORG_MAIN_SITE"
"""The starting cyborg's site directories, for the env's `.pth` (`process_env` sets it):
a ROS 2 process imports the cyborg that started it, not the one whose `setup` wrote the
`.pth` last (two checkouts share one env; a deleted checkout would leave it pointing at
nothing). Without it, the `.pth` falls back to the directories recorded at setup."""


def _is_ros2_env(prefix: Path) -> bool:
    """True in a ROS 2 env made by setup (its children inherit the variable instead)."""
    return (_site_packages(prefix) / MAIN_ENV_PTH).is_file()


def interfaces_dir() -> Path:
    """The interface packages shipped in the cyborg wheel (cyborg/data/ros2/<package>)."""
    return Path(str(resources.files("cyborg") / "data" / "ros2"))


def _base_python() -> str:
    """The interpreter the running cyborg's venv was made from (the same one if none)."""
    return str(getattr(sys, "_base_executable", None) or sys.executable)


# --- checks -------------------------------------------------------------------------------


def _toolchain_problems(distro: Distro | None) -> list[str]:
    problems: list[str] = []
    low, high = distro.python_range if distro is not None else ((0, 0), (99, 99))
    if distro is not None and not low <= sys.version_info[:2] <= high:
        problems.append(
            f"Python {sys.version_info.major}.{sys.version_info.minor} has no ROS 2 "
            f"{distro.title} wheels (they exist for {low[0]}.{low[1]}-{high[0]}.{high[1]})"
        )
    for compiler, package in (("gcc", "gcc"), ("g++", "g++")):
        if shutil.which(compiler) is None:
            problems.append(f"no C/C++ compiler: {compiler} not found (apt-get install {package})")
    include = Path(sysconfig.get_paths()["include"])
    if not (include / "Python.h").is_file():
        problems.append(
            f"Python headers missing: no {include / 'Python.h'} (apt-get install python3-dev)"
        )
    return problems


def _packages(interfaces: Path) -> list[Path]:
    return sorted(p for p in interfaces.iterdir() if p.is_dir() and _interface_files(p))


def _generator_versions(prefix: Path) -> list[str]:
    sp = _site_packages(prefix)
    found = [*sp.glob("ros_*.dist-info"), *sp.glob("rosidl*-info")]
    return sorted(p.name for p in found)


def package_key(package_dir: Path, env: Path, base: Path | None = None) -> str:
    """The cache key of one package: its definition files, the generators (those of `base`,
    the ROS 2 it is built against; default the env), this builder."""
    digest = hashlib.sha256()
    digest.update(f"python {sys.version_info[:2]}\n".encode())
    # a change of the build steps rebuilds
    digest.update(Path(_interfaces_module.__file__).read_bytes())
    digest.update(_interfaces_module.GENERATE.read_bytes())
    if base is not None:
        digest.update(f"base {base}\n".encode())
    for name in _generator_versions(base or env):
        digest.update(f"wheel {name}\n".encode())
    for path in sorted(p for p in package_dir.rglob("*") if p.is_file()):
        digest.update(f"file {path.relative_to(package_dir).as_posix()}\n".encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _package_current(env: Path, package_dir: Path, base: Path | None = None) -> bool:
    stamp = _read_stamp(env, package_dir.name)
    return (
        stamp is not None
        and stamp.get("key") == package_key(package_dir, env, base)
        and _extension(env, package_dir.name).is_file()
    )


def _wheels_installed(env: Path, distro: Distro) -> bool:
    sp = _site_packages(env)
    return (
        (sp / "rclpy").is_dir()
        and (env / "bin" / "rosidl").is_file()
        and (sp / "catkin_pkg").is_dir()
        and (env / ".cyborg-wheels").is_file()
        and (env / ".cyborg-wheels").read_text().split() == list(distro.wheels())
    )


def status(env: Path | None = None, interfaces: Path | None = None) -> tuple[bool, str]:
    """Whether the ROS 2 env is ready (venv, wheels, current interfaces), changing nothing."""
    interfaces = interfaces or interfaces_dir()
    install = sourced() if env is None else None
    if install is not None:
        return _sourced_status(install, interfaces)
    env = env or venv_dir()
    distro = selected()
    setup = f"cyborg ros2 setup --distro {distro.name}"
    if not python(env).is_file():
        return False, f"no ROS 2 {distro.title} env at {env} (run: {setup})"
    if not _wheels_installed(env, distro):
        return False, f"ROS 2 {distro.title} wheels not installed in {env} (run: {setup})"
    stale = [p.name for p in _packages(interfaces) if not _package_current(env, p)]
    if stale:
        return False, f"interfaces to build: {', '.join(stale)} (run: {setup})"
    if not _pth_current(env):
        return False, f"{env} does not point at this cyborg (run: {setup})"
    return True, f"ROS 2 {distro.title} env ready at {env} (python {python(env)})"


# --- steps --------------------------------------------------------------------------------


def _make_venv(env: Path) -> bool:
    if python(env).is_file():
        return False
    env.parent.mkdir(parents=True, exist_ok=True)
    done = _run([_base_python(), "-m", "venv", str(env)])
    if done.returncode != 0:
        shutil.rmtree(env, ignore_errors=True)
        raise Ros2SetupError(
            [
                f"cannot make a venv with {_base_python()}: {_last_line(done.stderr + done.stdout)}"
                " (apt-get install python3-venv)"
            ]
        )
    return True


def _install_wheels(env: Path, distro: Distro) -> bool:
    if _wheels_installed(env, distro):
        return False
    recorded = (env / DISTRO_FILE).read_text().strip() if (env / DISTRO_FILE).is_file() else ""
    if recorded and recorded != distro.name:
        raise Ros2SetupError(
            [
                f"{env} holds ROS 2 {recorded.capitalize()}, not {distro.title}: "
                f"set CYBORG_ROS2_ENV to another folder, or remove {env}"
            ]
        )
    wheels = distro.wheels()
    done = _run(
        [str(python(env)), "-m", "pip", "install", "-q", "--disable-pip-version-check", *wheels]
    )
    if done.returncode != 0:
        raise Ros2SetupError(
            [
                f"cannot install the ROS 2 {distro.title} wheels from the package index: "
                f"{_last_line(done.stderr + done.stdout)}"
            ]
        )
    (env / ".cyborg-wheels").write_text("\n".join(wheels) + "\n")
    (env / DISTRO_FILE).write_text(distro.name + "\n")
    return True


def _main_site_dirs() -> list[str]:
    """The running cyborg's site directories, in its own order."""
    dirs = [*site.getsitepackages()]
    user = site.getusersitepackages()
    if site.ENABLE_USER_SITE and user:
        dirs.append(user)
    return [d for d in dict.fromkeys(dirs) if Path(d).is_dir()]


def _pth_text() -> str:
    recorded = os.pathsep.join(_main_site_dirs())
    lines = [
        "# Made by `cyborg ros2 setup`: the starting cyborg's site directories (from",
        f"# ${MAIN_SITE_VAR}, else those of the cyborg that ran setup), after this venv's",
        "# own, so `import cyborg` works and the ROS 2 packages win name clashes.",
        # one statement, no comprehension: site runs the line with exec() in a function,
        # whose names a comprehension's own scope would not see
        f"import os, site; list(map(site.addsitedir, filter(None, (os.environ.get("
        f"{MAIN_SITE_VAR!r}) or {recorded!r}).split(os.pathsep))))",
    ]
    return "\n".join(lines) + "\n"


def _pth_current(env: Path) -> bool:
    try:
        return (_site_packages(env) / MAIN_ENV_PTH).read_text() == _pth_text()
    except OSError:
        return False


def _write_pth(env: Path) -> None:
    if not _pth_current(env):
        (_site_packages(env) / MAIN_ENV_PTH).write_text(_pth_text())


def remove_package(name: str, env: Path | None = None) -> None:
    """Uninstall an interface package this builder made (a wheel's package is refused)."""
    env = env or venv_dir()
    if _read_stamp(env, name) is None:
        raise Ros2SetupError([f"{name} was not built by cyborg ros2 setup in {env}"])
    _remove_package(env, name)


@contextlib.contextmanager
def _locked(env: Path, say: Callable[[str], None]) -> Iterator[None]:
    """One builder at a time per env (two test sessions, or a user and a test, at once)."""
    env.parent.mkdir(parents=True, exist_ok=True)
    with open(env.with_name(env.name + ".lock"), "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            say(f"waiting for another setup of {env}")
            fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def ensure(
    env: Path | None = None,
    interfaces: Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> SetupReport:
    """Make the ROS 2 env and build the interfaces that are not current (cached)."""
    started = time.monotonic()
    interfaces = interfaces or interfaces_dir()
    say = progress or (lambda _msg: None)
    install = sourced() if env is None else None
    if install is not None:
        return _ensure_overlay(install, interfaces, say, started)
    env = env or venv_dir()
    distro = selected()
    problems = _toolchain_problems(distro)
    if not interfaces.is_dir():
        problems.append(f"no interface definitions at {interfaces}")
    if problems:
        raise Ros2SetupError(problems)
    report = SetupReport(venv=env, distro=distro.name)
    with _locked(env, say):
        if not python(env).is_file():
            say(f"making the ROS 2 {distro.title} venv at {env}")
        report.created = _make_venv(env)
        if not _wheels_installed(env, distro):
            say(f"installing the ROS 2 {distro.title} wheels (about 250 MB)")
        report.installed = _install_wheels(env, distro)
        _write_pth(env)
        for package_dir in _packages(interfaces):
            if _package_current(env, package_dir):
                report.current.append(package_dir.name)
                continue
            say(f"building the {package_dir.name} interfaces")
            build_package(env, package_dir, package_key(package_dir, env))
            report.built.append(package_dir.name)
    report.seconds = time.monotonic() - started
    return report


# --- a sourced install (a robot's own ROS 2) -------------------------------------------------


def _sourced_status(install: Install, interfaces: Path) -> tuple[bool, str]:
    overlay = overlay_dir(install.distro)
    stale = [
        p.name
        for p in _packages(interfaces)
        if provided(install, p.name) is None and not _package_current(overlay, p, install.base)
    ]
    if stale:
        return False, (
            f"sourced ROS 2 {install.distro.capitalize()} at {install.base}: interfaces to "
            f"build into {overlay}: {', '.join(stale)} (run: cyborg ros2 setup)"
        )
    return True, (
        f"ROS 2 {install.distro.capitalize()} (sourced, {install.base}) ready, "
        f"cyborg's interfaces in {overlay} (python {sys.executable})"
    )


def _ensure_overlay(
    install: Install, interfaces: Path, say: Callable[[str], None], started: float
) -> SetupReport:
    """Build the interfaces the sourced install lacks into the overlay; make no venv."""
    overlay = overlay_dir(install.distro)
    report = SetupReport(venv=overlay, distro=install.distro, sourced=True)
    problems = [p for p in _toolchain_problems(None) if "wheels" not in p]
    if problems:
        raise Ros2SetupError(problems)
    run_env = sourced_process_env(install, dict(os.environ))
    wanted = []
    for package_dir in _packages(interfaces):
        if provided(install, package_dir.name) is not None:
            report.provided.append(package_dir.name)
        else:
            wanted.append(package_dir)
    if not wanted:  # the workspace has them all: nothing to write anywhere
        report.seconds = time.monotonic() - started
        return report
    with _locked(overlay, say):
        for package_dir in wanted:
            name = package_dir.name
            if _package_current(overlay, package_dir, install.base):
                report.current.append(name)
                continue
            say(f"building the {name} interfaces against {install.base} into {overlay}")
            build_package(
                overlay,
                package_dir,
                package_key(package_dir, overlay, install.base),
                base=install.base,
                python=Path(sys.executable),
                run_env=run_env,
            )
            report.built.append(name)
    report.seconds = time.monotonic() - started
    return report
