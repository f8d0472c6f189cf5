#!/usr/bin/env bash
# The main job: build the host tools (Release, in build/) and plan and execute
# a bundled scenario with the CLI (docs/scenarios.md): the paper's 3D map with
# an ocean current and an obstacle that appears while the vehicle is under way.
#   tools/run_example.sh [SCENARIO] [--json]
# Only the plan goes to stdout (with --json: one JSON object, so
# `tools/run_example.sh SCENARIO --json > plan.json` is valid JSON); the
# build's output and the command line go to stderr.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
build=${AUVPLAN_BUILD_PREFIX:-build}
scenario=tools/scenarios/paper_3d_current.yaml
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then scenario=$1; shift; fi

{
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build" -j "${AUVPLAN_JOBS:-2}" --target auvplan
  echo "+ auvplan plan $scenario $*"
} >&2
exec "$build/tools/cli/auvplan" plan "$scenario" "$@"
