"""Run one README block as a reader would: its lines in one bash shell, in order.

The block becomes a bash script (`script_for`): each line runs as printed, with its
output in `LOGS/N.out`. A line that ends is waited for (its exit code in `N.rc`); a
long-running one (`until` in its expectation) runs until its output shows the text,
then gets SIGINT as from Ctrl-C; a background line (`&`) runs on, the next line
waiting until it is ready, and gets SIGINT at the block's end. Job control is on
(`set -m`), so each of them is its own process group as in a terminal, where a
background job does not ignore SIGINT. `check(...)` then reads the logs against the
expectations and returns every problem found.
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path

from tests.readme.blocks import Block, Command
from tests.readme.expectations import EXPECT, Expect

HERE = Path(__file__).resolve().parent

PRELUDE = r"""set -m
cd "$CLONE"
_wait() {  # FILE TEXT SECONDS [PID]: until FILE holds TEXT (no longer once PID has ended)
  local end=$((SECONDS + $3))
  while ! grep -qF -- "$2" "$1" 2>/dev/null; do
    [ "$SECONDS" -ge "$end" ] && return 1
    if [ -n "${4:-}" ] && ! kill -0 "$4" 2>/dev/null; then
      grep -qF -- "$2" "$1" 2>/dev/null
      return
    fi
    sleep 0.2
  done
}
_stop() {  # PID: SIGINT to its group (Ctrl-C), SIGKILL after 30 s
  kill -INT -- "-$1" 2>/dev/null
  local end=$((SECONDS + 30))
  while kill -0 "$1" 2>/dev/null; do
    [ "$SECONDS" -ge "$end" ] && { kill -KILL -- "-$1" 2>/dev/null; break; }
    sleep 0.2
  done
  wait "$1" 2>/dev/null
}
: > "$LOGS/pids"
trap 'for _p in $(cat "$LOGS/pids"); do _stop "$_p"; done' EXIT
"""


def watcher_line(name: str) -> str:
    """The shell command of watcher `name` (with the test's own Python)."""
    if name == "greeter_ros2":
        return f"cyborg ros2 run {shlex.quote(str(HERE / 'watch_ros2.py'))}"
    return f'"$PY" {shlex.quote(str(HERE / "watchers.py"))} {name}'


def _command(i: int, cmd: Command, e: Expect) -> str:
    out, rc = f'"$LOGS/{i}.out"', f'"$LOGS/{i}.rc"'
    lines = [f"# {cmd.where}: {cmd.key}"]
    if e.skip:
        return "\n".join([*lines, f"echo skipped > {rc}"])
    if e.prepare:
        lines.append(f'{{ {e.prepare} ; }} > "$LOGS/{i}.prepare" 2>&1')
    stdin = "/dev/null"
    if e.stdin is not None:
        stdin = f'"$LOGS/{i}.in"'
    watch = ""
    if e.watch:
        watch = f'{watcher_line(e.watch)} > "$LOGS/{i}.watch" 2>&1; echo $? > "$LOGS/{i}.watchrc"'
    if cmd.background or e.until:
        marker = e.ready if cmd.background else e.until
        source = stdin if e.stdin is not None else "<(exec sleep 100000 2>/dev/null)"
        lines += [
            f"{cmd.text} > {out} 2>&1 < {source} &",
            "_p=$!",
            'echo "$_p" >> "$LOGS/pids"' if cmd.background else ":",
            f'if _wait {out} {shlex.quote(marker or "")} {int(e.timeout)} "$_p"; then',
            f"  sleep {e.hold}",
            f"  {watch or ':'}",
            "else",
            f'  echo "never showed (or ended first): {marker}" > "$LOGS/{i}.timeout"',
            "fi",
        ]
        if not cmd.background:
            lines += ['_stop "$_p"', f"echo 0 > {rc}"]
        else:
            lines.append(f"echo 0 > {rc}")
        return "\n".join(lines)
    if e.watch:  # started first, subscribed before the command runs
        lines += [
            f'{watcher_line(e.watch)} > "$LOGS/{i}.watch" 2>&1 &',
            "_w=$!",
            f'_wait "$LOGS/{i}.watch" LISTENING 30',
        ]
    lines += [f"{{ {cmd.text} ; }} > {out} 2>&1 < {stdin}", f"echo $? > {rc}"]
    if e.then:
        lines.append(f"{{ {e.then} ; }} >> {out} 2>&1")
    if e.watch:
        lines.append(f'wait "$_w"; echo $? > "$LOGS/{i}.watchrc"')
    return "\n".join(lines)


def script_for(block: Block, logs: Path, activate: bool) -> str:
    """The bash script of `block`; `activate`: begin with the README's activation line."""
    parts = [PRELUDE]
    if activate:
        parts.append(". .venv/bin/activate  # README: once per shell, before every cyborg line")
    unknown = [cmd.key for cmd in block.commands if cmd.key not in EXPECT]
    if unknown:
        raise AssertionError(f"{block.where}: commands with no expectation: {unknown}")
    for i, cmd in enumerate(block.commands):
        e = EXPECT[cmd.key]
        if e.stdin is not None:
            (logs / f"{i}.in").write_text(e.stdin)
        parts.append(_command(i, cmd, e))
    return "\n".join(parts) + "\n"  # the EXIT trap stops the background lines


def _read(path: Path) -> str:
    return path.read_text(errors="replace") if path.exists() else ""


def check(block: Block, logs: Path, clone: Path) -> list[str]:
    """Every way the block's commands missed their expectations (empty: all met)."""
    problems: list[str] = []
    for i, cmd in enumerate(block.commands):
        e = EXPECT[cmd.key]
        if e.skip:
            continue
        out = _read(logs / f"{i}.out")
        say = f"{cmd.where} `{cmd.key}`"
        tail = out[-1500:]
        rc = _read(logs / f"{i}.rc").strip()
        if rc == "":
            problems.append(f"{say}: never ran (the block stopped before it)")
            continue
        if rc != "0":
            problems.append(f"{say}: exit code {rc}:\n{tail}")
        if (logs / f"{i}.timeout").exists():
            problems.append(f"{say}: {_read(logs / f'{i}.timeout').strip()}:\n{tail}")
        for text in e.shows:
            if text not in out:
                problems.append(f"{say}: does not show {text!r}:\n{tail}")
        if "Traceback" in out:
            problems.append(f"{say}: a traceback:\n{tail}")
        if e.watch and _read(logs / f"{i}.watchrc").strip() != "0":
            problems.append(f"{say}: {e.watch} did not see it:\n{_read(logs / f'{i}.watch')}")
        if e.records:
            path = clone / e.records
            kinds = [json.loads(line).get("kind") for line in _read(path).splitlines()]
            if "state" not in kinds:
                problems.append(f"{say}: {e.records} has no state record ({len(kinds)} records)")
    return problems


def kill_namespace(holder_pid: int) -> None:
    """SIGKILL every process left in the namespace of `holder_pid` but the holder: all of
    them are the block's (a script that died early leaves its background jobs, which job
    control put in process groups of their own)."""
    import os
    import signal

    try:
        ours = os.readlink(f"/proc/{holder_pid}/ns/net")
    except OSError:
        return
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == holder_pid:
            continue
        try:
            if os.readlink(entry / "ns" / "net") == ours:
                os.kill(int(entry.name), signal.SIGKILL)
        except (OSError, ProcessLookupError):
            continue
