"""Generate, compile and install one ROS 2 interface package into the ROS 2 env.

The rosidl generators the build needs run in the env (`rosidl_generate.py`), then gcc/g++
build the five C libraries and the Python extension into the venv with an rpath, and the
generated Python package, headers, definitions and type descriptions are laid out as the
wheels lay theirs. This file's and that script's source are part of every package's cache
key: a change of the build steps rebuilds the packages once.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sysconfig
from collections.abc import Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from cyborg.middleware.ros2.env.common import (
    _INTERFACE_SUFFIXES,
    Ros2SetupError,
    _extension,
    _interface_files,
    _last_line,
    _read_stamp,
    _run,
    _site_packages,
    _stamp_path,
)

# the script that runs the needed rosidl generators in the ROS 2 env
GENERATE = Path(__file__).with_name("rosidl_generate.py")


def _idl_dependencies(idl_files: Iterable[Path]) -> set[str]:
    deps: set[str] = set()
    for path in idl_files:
        deps.update(re.findall(r'#include\s+"([A-Za-z0-9_]+)/', path.read_text()))
    return deps


def _dependency_closure(prefixes: Sequence[Path], name: str, direct: set[str]) -> list[str]:
    """Interface packages the generated code refers to, directly or through nested types
    (their definitions looked up in `prefixes`, first found wins)."""
    seen: set[str] = set()
    todo = list(direct)
    while todo:
        dep = todo.pop()
        if dep in seen or dep == name:
            continue
        seen.add(dep)
        share = next((p / "share" / dep for p in prefixes if (p / "share" / dep).is_dir()), None)
        if share is not None:
            todo.extend(_idl_dependencies(share.rglob("*.idl")))
    return sorted(seen)


def _numpy_include(python: Path, site_dirs: Sequence[Path]) -> str:
    """numpy's C headers (the Python extension needs them): beside the ROS 2 packages, else
    wherever the interpreter that builds finds numpy."""
    for sp in site_dirs:
        for found in (sp / "numpy" / "_core" / "include", sp / "numpy" / "core" / "include"):
            if found.is_dir():
                return str(found)
    done = _run([str(python), "-c", "import numpy; print(numpy.get_include())"])
    if done.returncode != 0:
        raise Ros2SetupError(["numpy is not importable: the interfaces' Python part needs it"])
    return done.stdout.strip()


def _compile_all(jobs: list[list[str]]) -> None:
    def one(cmd: list[str]) -> subprocess.CompletedProcess[str]:
        return _run(cmd)

    with ThreadPoolExecutor(max_workers=max(1, os.cpu_count() or 1)) as pool:
        for cmd, done in zip(jobs, pool.map(one, jobs), strict=True):
            if done.returncode != 0:
                raise Ros2SetupError([f"compiling {cmd[-1]} failed: {_first_error(done.stderr)}"])


def _first_error(stderr: str) -> str:
    for mark in ("undefined reference", "error"):
        for line in stderr.splitlines():
            if mark in line:
                return line.strip()
    return _last_line(stderr)


def _remove_package(env: Path, name: str) -> None:
    """Remove what an earlier build of `name` installed (only a package this builder made)."""
    lib = env / "lib"
    for path in lib.glob(f"lib{name}__rosidl_*.so"):
        path.unlink()
    for path in (_site_packages(env) / name, env / "include" / name, env / "share" / name):
        shutil.rmtree(path, ignore_errors=True)
    (env / "share" / "ament_index" / "resource_index" / "packages" / name).unlink(missing_ok=True)
    (env / "share" / "ament_index" / "resource_index" / "rosidl_interfaces" / name).unlink(
        missing_ok=True
    )


def _copy_tree(src: Path, dst: Path, suffixes: tuple[str, ...]) -> None:
    for path in src.rglob("*"):
        if path.is_file() and path.suffix in suffixes and "tmp" not in path.relative_to(src).parts:
            target = dst / path.relative_to(src)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, target)


def build_package(
    env: Path,
    package_dir: Path,
    key: str,
    *,
    base: Path | None = None,
    python: Path | None = None,
    run_env: dict[str, str] | None = None,
) -> None:
    """Generate, compile and install one interface package into `env`; `key` goes into
    its stamp (see `build.package_key`). The ROS 2 it builds against is `base` (default:
    the env itself, a venv with the wheels; a sourced install for an overlay), whose
    generators run with `python` in `run_env`."""
    name = package_dir.name
    base = base or env
    python = python or env / "bin" / "python"
    sp = _site_packages(env)
    if (sp / name).exists() and _read_stamp(env, name) is None:
        raise Ros2SetupError(
            [f"{name} is already provided by a ROS 2 wheel in {env}; rename the package"]
        )
    build = env / "cyborg-build" / name
    shutil.rmtree(build, ignore_errors=True)
    gen = build / "gen"
    files = [p.relative_to(package_dir).as_posix() for p in _interface_files(package_dir)]
    if run_env is None:
        run_env = {**os.environ, "AMENT_PREFIX_PATH": str(env)}
        run_env.pop("PYTHONPATH", None)
    done = _run(
        [str(python), str(GENERATE), str(gen), str(base / "share"), name, *files],
        env=run_env,
        cwd=package_dir,
    )
    if done.returncode != 0 or not (gen / "py").is_dir():
        raise Ros2SetupError(
            [f"rosidl generate failed for {name}: {_last_line(done.stderr + done.stdout)}"]
        )
    _remove_package(env, name)

    # headers, as the wheels lay them out: include/<pkg>/<pkg>/msg/...
    include = env / "include" / name / name
    for generator in ("c", "fastrtps_c", "introspection_c"):
        _copy_tree(gen / generator, include, (".h",))
    # definitions and the ament index, so other packages and tools find this one
    share = env / "share" / name
    _copy_tree(package_dir, share, (*_INTERFACE_SUFFIXES, ".xml"))
    _copy_tree(gen / "c", share, (".json",))
    idls = sorted((gen / "py" / "tmp").rglob("*.idl"))
    for idl in idls:
        target = share / idl.relative_to(gen / "py" / "tmp")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(idl, target)
    index = env / "share" / "ament_index" / "resource_index"
    (index / "packages").mkdir(parents=True, exist_ok=True)
    (index / "packages" / name).write_text("")
    (index / "rosidl_interfaces").mkdir(parents=True, exist_ok=True)
    (index / "rosidl_interfaces" / name).write_text(
        "\n".join(p.relative_to(gen / "py" / "tmp").as_posix() for p in idls) + "\n"
    )

    prefixes = list(dict.fromkeys((env, base)))
    deps = _dependency_closure(prefixes, name, _idl_dependencies(idls) | _implicit_deps(files))
    lib = env / "lib"
    lib.mkdir(parents=True, exist_ok=True)
    includes = [f"-I{env / 'include' / name}"]
    for prefix in prefixes:
        headers = prefix / "include"
        if headers.is_dir():
            includes += [
                f"-I{p}" for p in sorted(headers.iterdir()) if p.is_dir() and p.name != name
            ]
            includes.append(f"-I{headers}")  # fastcdr and fastdds lay their headers out flat
    py_include = sysconfig.get_paths()["include"]
    numpy_include = _numpy_include(python, [_site_packages(p) for p in prefixes])
    common = ["-fPIC", "-O1", "-w", *includes]
    link_common = ["-shared"]
    for prefix in prefixes:
        link_common += [f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}"]
    libs_in = [p / "lib" for p in prefixes]
    obj = build / "obj"

    def objects(
        kind: str, sources: list[Path], compiler: str, extra: list[str]
    ) -> tuple[list[list[str]], list[str]]:
        jobs, outs = [], []
        for i, src in enumerate(sources):
            out = obj / kind / f"{i}_{src.stem}.o"
            out.parent.mkdir(parents=True, exist_ok=True)
            std = ["-std=c++17"] if compiler == "g++" else ["-std=c11"]
            jobs.append([compiler, *std, *common, *extra, "-c", "-o", str(out), str(src)])
            outs.append(str(out))
        return jobs, outs

    c_files = sorted((gen / "c").rglob("*.c"))
    ts_c_files = sorted((gen / "c").rglob("*.cpp"))
    fastrtps_files = sorted((gen / "fastrtps_c").rglob("*.cpp"))
    introspection_files = sorted((gen / "introspection_c").rglob("*.c"))
    py_files = sorted(
        p for p in (gen / "py").rglob("*_s.c") if "tmp" not in p.relative_to(gen / "py").parts
    )
    ep_file = gen / "py" / f"_{name}_s.ep.rosidl_typesupport_c.c"
    py_extra = [f"-I{py_include}", f"-I{numpy_include}"]

    units = {
        "generator_c": objects("generator_c", c_files, "gcc", []),
        "typesupport_c": objects("typesupport_c", ts_c_files, "g++", []),
        "typesupport_fastrtps_c": objects("typesupport_fastrtps_c", fastrtps_files, "g++", []),
        "typesupport_introspection_c": objects(
            "typesupport_introspection_c", introspection_files, "gcc", []
        ),
        "generator_py": objects("generator_py", py_files, "gcc", py_extra),
        "ext": objects("ext", [ep_file], "gcc", py_extra),
    }
    _compile_all([job for jobs, _ in units.values() for job in jobs])

    def libname(kind: str, pkg: str = name) -> str:
        return f"-l{pkg}__rosidl_{kind}"

    def dep_libs(kind: str) -> list[str]:
        return [
            libname(kind, d)
            for d in deps
            if any((where / f"lib{d}__rosidl_{kind}.so").is_file() for where in libs_in)
        ]

    strict = ["-Wl,--no-undefined"]
    links: list[tuple[str, str, list[str]]] = [
        (
            "generator_c",
            "gcc",
            [*strict, *dep_libs("generator_c"), "-lrosidl_runtime_c", "-lrcutils"],
        ),
        (
            "typesupport_c",
            "g++",
            [
                *strict,
                libname("generator_c"),
                *dep_libs("typesupport_c"),
                *dep_libs("generator_c"),
                "-lrosidl_typesupport_c",
                "-lrosidl_runtime_c",
                "-lrcpputils",
                "-lrcutils",
            ],
        ),
        (
            "typesupport_fastrtps_c",
            "g++",
            [
                *strict,
                libname("generator_c"),
                *dep_libs("typesupport_fastrtps_c"),
                *dep_libs("generator_c"),
                "-lrosidl_typesupport_fastrtps_c",
                "-lrosidl_runtime_c",
                "-lfastcdr",
                "-lrmw",
                "-lrcutils",
            ],
        ),
        (
            "typesupport_introspection_c",
            "gcc",
            [
                *strict,
                libname("generator_c"),
                *dep_libs("typesupport_introspection_c"),
                "-lrosidl_typesupport_introspection_c",
                "-lrosidl_runtime_c",
                "-lrcutils",
            ],
        ),
        # Python symbols come from the interpreter that loads it, as for any extension
        (
            "generator_py",
            "gcc",
            [
                libname("generator_c"),
                libname("typesupport_c"),
                *dep_libs("generator_py"),
                *dep_libs("typesupport_c"),
                *dep_libs("generator_c"),
                "-lrosidl_runtime_c",
                "-lrcutils",
            ],
        ),
    ]
    link_jobs = []
    for kind, compiler, libs in links:
        out = lib / f"lib{name}__rosidl_{kind}.so"
        link_jobs.append((kind, [compiler, *link_common, "-o", str(out), *units[kind][1], *libs]))
    # each library links against the ones before it: link in order
    for kind, cmd in link_jobs:
        done = _run(cmd)
        if done.returncode != 0:
            raise Ros2SetupError([f"linking {name} {kind} failed: {_first_error(done.stderr)}"])

    # the generated Python package and its type support extension
    pkg_py = sp / name
    _copy_tree(gen / "py", pkg_py, (".py",))
    (pkg_py / "__init__.py").touch()
    done = _run(
        [
            "gcc",
            *link_common,
            "-o",
            str(_extension(env, name)),
            *units["ext"][1],
            libname("generator_py"),
            libname("typesupport_c"),
            libname("generator_c"),
            "-lrosidl_runtime_c",
        ]
    )
    if done.returncode != 0:
        raise Ros2SetupError([f"linking {name} extension failed: {_first_error(done.stderr)}"])
    _stamp_path(env, name).write_text(json.dumps({"key": key, "files": files}, indent=1) + "\n")
    shutil.rmtree(build / "obj", ignore_errors=True)


def _implicit_deps(files: Sequence[str]) -> set[str]:
    """Packages a service or an action refers to without naming them."""
    deps: set[str] = set()
    if any(f.endswith(".srv") for f in files):
        deps |= {"service_msgs", "builtin_interfaces"}
    if any(f.endswith(".action") for f in files):
        deps |= {"action_msgs", "unique_identifier_msgs", "builtin_interfaces", "service_msgs"}
    return deps
