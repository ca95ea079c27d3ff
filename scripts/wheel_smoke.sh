#!/usr/bin/env bash
# Smoke-test the package a user installs: build the wheel, install it (not editable) into a
# fresh venv outside the source tree, and run the README's commands against that install.
# Fails loudly (non-zero exit, the failing step named) on the first problem.
#   scripts/wheel_smoke.sh            # uses python3
#   PYTHON=/usr/bin/python3 scripts/wheel_smoke.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
python=${PYTHON:-python3}
work=$(mktemp -d "${TMPDIR:-/tmp}/cyborg-wheel-smoke.XXXXXX")
server_pid=""

cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -INT "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

step() { printf '\n== wheel smoke: %s\n' "$*"; }
fail() { printf '\nwheel smoke FAILED: %s\n' "$*" >&2; exit 1; }

step "build the wheel"
# a clean copy, so that a stale build/ folder cannot add files the wheel would not have
mkdir -p "$work/tree"
cp -r "$root/src" "$root/ros" "$root/pyproject.toml" "$root/README.md" "$work/tree/"
find "$work/tree" \( -name __pycache__ -o -name '*.egg-info' \) -prune -exec rm -rf {} +
"$python" -m venv "$work/build-venv"
"$work/build-venv/bin/python" -m pip install -q --disable-pip-version-check build \
  || fail "installing the 'build' tool"
"$work/build-venv/bin/python" -m build --wheel --outdir "$work/dist" "$work/tree" >"$work/build.log" 2>&1 \
  || { cat "$work/build.log" >&2; fail "building the wheel"; }
wheel=$(ls "$work"/dist/cyborg-*.whl)
echo "built $(basename "$wheel")"

step "install it into a fresh venv"
"$python" -m venv "$work/venv"
"$work/venv/bin/python" -m pip install -q --disable-pip-version-check "$wheel" \
  || fail "installing the wheel"
cyborg="$work/venv/bin/cyborg"
export CYBORG_HOME="$work/home"
cd "$work"   # away from the source tree: only the installed package can be imported
"$work/venv/bin/python" - <<'PY' || fail "the installed package is not the one imported"
import cyborg, sys
assert "site-packages" in cyborg.__file__, cyborg.__file__
print("imports", cyborg.__file__)
PY

check_stderr() {  # no traceback and no ERROR line in a step's stderr
  if grep -E "Traceback|^ERROR" "$1" >/dev/null; then
    cat "$1" >&2
    fail "$2 wrote a traceback or an ERROR line"
  fi
}

step "cyborg check"
"$cyborg" check 2>"$work/err" || { cat "$work/err" >&2; fail "cyborg check"; }
check_stderr "$work/err" "cyborg check"

step "cyborg graph -o x.svg"
"$cyborg" graph -o x.svg 2>"$work/err" || { cat "$work/err" >&2; fail "cyborg graph"; }
grep -q "<svg" x.svg || fail "cyborg graph wrote no SVG"
check_stderr "$work/err" "cyborg graph"

step "cyborg demo --script"
cat >script.txt <<'TXT'
/until idle 300
hello
/wait 3
/event music_play
/wait 5
/quit
TXT
"$cyborg" demo --script script.txt >"$work/out" 2>"$work/err" \
  || { cat "$work/out" "$work/err" >&2; fail "cyborg demo --script"; }
grep -q "demo ended after" "$work/out" || { cat "$work/out" >&2; fail "the demo did not end"; }
check_stderr "$work/err" "cyborg demo --script"

step "cyborg dashboard: page, static file, websocket"
# job control on: a background job of a script otherwise starts with SIGINT ignored, and the
# Ctrl+C this step sends would not reach it
set -m
"$cyborg" dashboard --port 0 >"$work/dash.out" 2>"$work/dash.err" &
server_pid=$!
set +m
url=""
for _ in $(seq 1 300); do
  url=$(sed -n 's/^dashboard: \(http:[^ ]*\).*/\1/p' "$work/dash.out")
  [ -n "$url" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$work/dash.err" >&2; fail "cyborg dashboard exited"; }
  sleep 0.1
done
[ -n "$url" ] || { cat "$work/dash.err" >&2; fail "cyborg dashboard did not print its address"; }
echo "serving $url"
"$work/venv/bin/python" - "$url" <<'PY' || { cat "$work/dash.err" >&2; fail "the dashboard"; }
import asyncio, json, sys, urllib.request
import websockets

base = sys.argv[1].rstrip("/")
page = urllib.request.urlopen(base + "/", timeout=30).read().decode()
assert "static/app.js" in page, "the page does not load app.js"
for name in ("app.js", "style.css"):
    body = urllib.request.urlopen(f"{base}/static/{name}", timeout=30).read()
    assert body, f"static/{name} is empty"

from cyborg.tools.console.app import fetch_secret

async def talk() -> None:
    ws_url = base.replace("http", "ws", 1) + "/ws"
    secret = fetch_secret(ws_url)  # the per-run secret, fetched as `cyborg console` does
    headers = {"Authorization": f"Bearer {secret}"}
    async with websockets.connect(ws_url, open_timeout=30, additional_headers=headers) as ws:
        first = json.loads(await asyncio.wait_for(ws.recv(), 30))
        assert isinstance(first, dict) and "type" in first, first
        print("websocket says", first["type"])

asyncio.run(talk())
print("page, static files and websocket answer")
PY
kill -INT "$server_pid"
wait "$server_pid" || fail "cyborg dashboard did not exit cleanly on SIGINT"
server_pid=""
check_stderr "$work/dash.err" "cyborg dashboard"

step "cyborg bench --quick --json"
"$cyborg" bench --quick --json >"$work/bench.json" 2>"$work/err" \
  || { cat "$work/err" >&2; fail "cyborg bench --quick --json"; }
"$work/venv/bin/python" - "$work/bench.json" <<'PY' || fail "cyborg bench --json did not write JSON lines"
import json, sys
lines = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]  # one figure a line
assert lines, "no figures"
print(len(lines), "benchmark figures")
PY
check_stderr "$work/err" "cyborg bench"
cat "$work/bench.json"  # the figures, for the log (CI reads them here)

printf '\nwheel smoke: all steps passed\n'
