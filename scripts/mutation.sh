#!/usr/bin/env bash
# Mutation testing with mutmut 3 over the modules where a silent break costs most.
#
# Each module gets its own copy of the project under .mutation/<name>/ and is run
# against the test files that should catch its mutants only; within those, mutmut
# runs each mutant against just the tests that reach the mutated function.
#
#   scripts/mutation.sh                 every module of the table below
#   scripts/mutation.sh emotion-model   some of them (names from the table)
#   JOBS=2 scripts/mutation.sh ...      mutants run in parallel (default 1: a shared machine)
#
# Per module: .mutation/<name>.survivors (mutmut's list of surviving mutants, with
# `mutmut show` of each) and a line "name killed/total score" on stdout and in
# .mutation/scores.txt. A second run keeps the results of mutants already tried (mutmut
# does not retry them when only the tests changed): FRESH=1 starts the modules over.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs=${JOBS:-1}

# name  module  tests that should catch its mutants (cheapest first)
TARGETS=(
  "emotion-model        src/cyborg/emotion/model.py             tests/emotion"
  "motivator-formulas   src/cyborg/motivator/formulas.py        tests/motivator/test_motivator_formulas.py tests/motivator/test_motivator_boundaries.py"
  "understanding        src/cyborg/navigation/understanding.py  tests/navigation/test_understanding.py"
  "gatekeeper           src/cyborg/gatekeeper.py     tests/controller/test_gatekeeper.py"
  "controller-runner    src/cyborg/controller/runner.py         tests/controller"
  "controller-node      src/cyborg/controller/node.py           tests/controller"
  "motivator-node       src/cyborg/motivator/node.py            tests/motivator"
  "planner              src/cyborg/maps/planner.py              tests/base/test_planner_parts.py tests/base/test_planner.py"
  "map-reader           src/cyborg/maps/arnl_map.py             tests/base/test_map_parts.py tests/base/test_arnl_map.py tests/base/test_map_reader_mistakes.py"
  "dashboard-auth       src/cyborg/tools/dashboard/guard.py     tests/tools/test_guard_parts.py tests/tools/test_dashboard_guard.py tests/tools/test_server.py"
  "goal-handling        src/cyborg/node/actions.py              tests/node"
  "loop-queue           src/cyborg/middleware/loop_queue.py     tests/middleware"
  "ros-topics           src/cyborg/middleware/ros1/topics.py     tests/ros/test_adapter.py"
  "ros-actions          src/cyborg/middleware/ros1/actions.py    tests/ros/test_action_wire.py tests/ros/test_adapter.py"
)
# the ROS adapters' tests make the test process a rospy node, and rospy allows one per
# process: their mutants run from mutmut's fork server, which forks each worker from a
# process that has collected the tests but run none
SPAWNED=(ros-topics ros-actions)

if [ ! -x .venv/bin/mutmut ]; then
  bash scripts/test.sh --co -q >/dev/null
  .venv/bin/python -m pip install -q --disable-pip-version-check 'mutmut>=3.3,<4'
fi

wanted=("$@")
mkdir -p .mutation
for line in "${TARGETS[@]}"; do
  read -r name module tests <<<"$line"
  selection=$(printf '"%s", ' $tests)
  if [ ${#wanted[@]} -gt 0 ] && [[ ! " ${wanted[*]} " =~ " $name " ]]; then
    continue
  fi
  work=.mutation/$name
  if [ "${FRESH:-0}" = 1 ]; then rm -rf "$work"; fi
  mkdir -p "$work"
  # a fresh copy of the project; mutmut's own state (mutants/) is kept between runs
  find "$work" -mindepth 1 -maxdepth 1 ! -name mutants -exec rm -rf {} +
  tar -c --exclude=__pycache__ src tests ros examples docs pyproject.toml README.md | tar -x -C "$work"
  cat >>"$work/pyproject.toml" <<TOML

[tool.mutmut]
source_paths = ["src"]
only_mutate = ["$module"]
pytest_add_cli_args_test_selection = [${selection%, }]
pytest_add_cli_args = ["-p", "no:cacheprovider", "-x", "-q"]
also_copy = ["ros/", "examples/", "docs/", "README.md"]
TOML
  if [[ " ${SPAWNED[*]} " =~ " $name " ]]; then
    echo 'process_isolation = "forkserver"' >>"$work/pyproject.toml"
  fi
  started=$(date +%s)
  (cd "$work" && nice -n 10 "$root/.venv/bin/mutmut" run --max-children "$jobs" >run.log 2>&1) ||
    { echo "$name: mutmut failed, see $work/run.log" >&2; tail -20 "$work/run.log" >&2; continue; }
  took=$(($(date +%s) - started))
  (cd "$work" && "$root/.venv/bin/mutmut" export-cicd-stats >/dev/null &&
    "$root/.venv/bin/mutmut" results >results.txt 2>&1 || true)
  survivors=.mutation/$name.survivors
  : >"$survivors"
  grep -E ': (survived|no tests|timeout|suspicious)' "$work/results.txt" | while read -r mutant status; do
    mutant=${mutant%:}
    printf '=== %s %s\n' "$mutant" "$status" >>"$survivors"
    (cd "$work" && "$root/.venv/bin/mutmut" show "$mutant" >>"$root/$survivors" 2>&1 || true)
  done
  "$root/.venv/bin/python" - "$work/mutants/mutmut-cicd-stats.json" "$name" "$took" <<'PY' | tee -a .mutation/scores.txt
import json, sys
path, name, took = sys.argv[1:]
s = json.load(open(path))
killed = s["killed"] + s.get("timeout", 0) + s.get("caught_by_type_check", 0)
total = s["total"] - s.get("skipped", 0)
score = 100.0 * killed / total if total else 0.0
print(f"{name}: {killed}/{total} killed ({score:.1f} %), survived {s['survived']}, "
      f"no tests {s.get('no_tests', 0)}, suspicious {s.get('suspicious', 0)}; {took} s")
PY
done
