"""README.md's and each example README's commands, run literally in a fresh venv made the way
the README says, with the whole system running; each asserts its documented result.

The commands are parsed from the markdown files (`tests.readme.blocks`), so a README
change is tested; what each must do is in `tests.readme.expectations`, keyed by the
command's text, and a command the table does not know fails the fast test below. The
long test makes a copy of this checkout (its tracked files as they are on disk), runs
the quick start there (`scripts/setup.sh && .venv/bin/cyborg demo`: the venv, the
install), then every other block in one bash shell per block, inside a private network
namespace with only loopback (so the default ports, 11311 and 8765, and DDS traffic
are the test's alone). The environment is the machine's, plus a fresh CYBORG_HOME,
ROS_HOME and ROS_LOG_DIR, ROS_HOSTNAME=localhost, and a copy of the ROS 2 env
(CYBORG_ROS2_ENV), so `cyborg ros2 setup` does not point the shared one at this copy
(the copy's compiled interfaces still load their libraries from the original, by their
RUNPATH: the original stays where `cyborg ros2 setup` made it).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.readme.blocks import Block, commands_of, parse, strip_comment
from tests.readme.expectations import EXPECT, QUICK_START

ROOT = Path(__file__).resolve().parents[2]
DOCUMENTS = [
    "README.md",
    *sorted(str(p.relative_to(ROOT)) for p in ROOT.glob("examples/*/README.md")),
]


def _blocks() -> list[Block]:
    return [block for doc in DOCUMENTS for block in parse(ROOT / doc, doc)]


# -- the parser and the table (fast) ------------------------------------------------


def test_every_documented_command_is_known_and_every_entry_documented() -> None:
    documented = {cmd.key: cmd.where for block in _blocks() for cmd in block.commands}
    unknown = {key: where for key, where in documented.items() if key not in EXPECT}
    assert not unknown, f"README commands with no expectation in tests/readme: {unknown}"
    stale = sorted(set(EXPECT) - set(documented))
    assert not stale, f"expectations of commands no README prints any more: {stale}"


def test_comments_continuations_and_background_lines() -> None:
    lines = [
        "cyborg ros up &                   # a master if none runs",
        "# a comment line",
        "",
        "cyborg demo --add a.yaml \\",
        "            --plugin x=a.py:start",
        "rostopic pub -1 /t std_msgs/String \"data: '# not a comment'\"",
        "a && b",
    ]
    got = [(c.key, c.background, c.where) for c in commands_of(lines, "R.md", 10)]
    assert got == [
        ("cyborg ros up", True, "R.md:10"),
        ("cyborg demo --add a.yaml --plugin x=a.py:start", False, "R.md:13"),
        ("rostopic pub -1 /t std_msgs/String \"data: '# not a comment'\"", False, "R.md:15"),
        ("a && b", False, "R.md:16"),
    ]
    assert strip_comment("echo a#b # c") == "echo a#b"


def test_a_block_that_never_closes_is_an_error(tmp_path: Path) -> None:
    doc = tmp_path / "R.md"
    doc.write_text("text\n```sh\ncyborg check\n")
    with pytest.raises(ValueError, match=r"R\.md:2: a code block is never closed"):
        parse(doc)


def test_only_shell_blocks_are_commands(tmp_path: Path) -> None:
    doc = tmp_path / "R.md"
    doc.write_text("```\nnot a command\n```\n```yaml\nkey: value\n```\n```sh\ncyborg check\n```\n")
    assert [[c.key for c in b.commands] for b in parse(doc)] == [["cyborg check"]]


# -- every block, run (slow) --------------------------------------------------------


def _copy_checkout(dest: Path) -> None:
    files = (
        subprocess.run(
            ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True, timeout=60
        )
        .stdout.decode()
        .split("\0")
    )
    for name in filter(None, files):
        source = ROOT / name
        if not source.exists() and not source.is_symlink():
            continue  # deleted in the work tree, not yet committed
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, target, follow_symlinks=False)


@pytest.fixture(scope="module")
def machine(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    """A fresh copy of the checkout, set up by the README's quick start (outside the private
    namespace: pip may need the package index), and the environment the blocks run in."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not run from a git checkout")
    base = tmp_path_factory.mktemp("readme")
    clone = base / "cyborg"
    _copy_checkout(clone)
    env = dict(os.environ)
    for name in ("PYTHONPATH", "VIRTUAL_ENV", "ROS_MASTER_URI", "ROS_DOMAIN_ID"):
        env.pop(name, None)
    env.update(
        CYBORG_HOME=str(base / "home"),
        ROS_HOME=str(base / "ros_home"),
        ROS_LOG_DIR=str(base / "ros_log"),
        ROS_HOSTNAME="localhost",
        PY=sys.executable,
        CLONE=str(clone),
    )
    from cyborg.middleware.ros2 import env as ros2env

    shared = ros2env.venv_dir()
    if ros2env.python(shared).is_file():
        copy = base / "ros2env"
        subprocess.run(["cp", "-a", str(shared), str(copy)], check=True, timeout=300)
        env["CYBORG_ROS2_ENV"] = str(copy)
    logs = base / "quick-start"
    logs.mkdir()
    quick = subprocess.run(
        ["bash", "-c", f"cd {clone} && {QUICK_START}"],
        env=env,
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=EXPECT[QUICK_START].timeout,
    )
    out = quick.stdout + quick.stderr
    return {"clone": clone, "env": env, "base": base, "quick": (quick.returncode, out)}


@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_the_quick_start_sets_up_and_runs_the_demo(machine: dict[str, object]) -> None:
    code, out = machine["quick"]  # type: ignore[misc]
    assert code == 0, out[-3000:]
    for text in EXPECT[QUICK_START].shows:
        assert text in out, out[-3000:]
    assert "Traceback" not in out


def _cases() -> list[object]:
    cases: list[object] = []
    for block in _blocks():
        if [c.key for c in block.commands] == [QUICK_START]:
            continue  # the fixture's
        # a command the table does not know: the test above says so; this block runs and fails
        known = [EXPECT[c.key] for c in block.commands if c.key in EXPECT]
        xfail = next((e.xfail for e in known if e.xfail), "")
        marks = [pytest.mark.xfail(reason=xfail, strict=False)] if xfail else []
        cases.append(pytest.param(block, id=block.where, marks=marks))
    return cases


@pytest.mark.slow
@pytest.mark.timeout(3600)
@pytest.mark.parametrize("block", _cases())
def test_a_readme_block_does_what_it_says(block: Block, machine: dict[str, object]) -> None:
    from tests.netns_hosts import Host, holder, require_namespaces
    from tests.readme.runner import check, kill_namespace, script_for

    reasons = [EXPECT[c.key].skip for c in block.commands if c.key in EXPECT]
    if reasons and all(reasons):
        pytest.skip("; ".join(reasons))
    require_namespaces()
    code, out = machine["quick"]  # type: ignore[misc]
    assert code == 0, f"the quick start failed:\n{out[-2000:]}"
    clone, base = Path(str(machine["clone"])), Path(str(machine["base"]))
    logs = base / block.where.replace("/", "_").replace(":", "_")
    logs.mkdir()
    env = dict(machine["env"], LOGS=str(logs))  # type: ignore[arg-type]
    activate = block.commands[0].key != ". .venv/bin/activate"
    script = logs / "block.sh"
    script.write_text(script_for(block, logs, activate))
    host = Host("readme", "127.0.0.1", logs, env, holder(logs / "netns.ready"))
    total = sum(EXPECT[c.key].timeout + EXPECT[c.key].hold + 30 for c in block.commands)
    problems: list[str] = []
    try:
        # output to a file, not a pipe: a process the script leaves cannot hold the test up
        shell = host.start(["bash", str(script)], "block.log")
        try:
            shell.wait(timeout=total)
        except subprocess.TimeoutExpired:
            problems.append(f"{block.where}: the block took over {total:.0f} s")
    finally:
        kill_namespace(host.holder.pid)
        host.close()
    problems += check(block, logs, clone)
    assert not problems, "\n\n".join(problems)
