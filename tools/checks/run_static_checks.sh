#!/usr/bin/env bash
# Static checks, each failing the script on any finding:
#   1. clang-format --dry-run --Werror on every C++ source of ours
#   2. clang-tidy (.clang-tidy) on core/, node/, port_linux/ (and with --all tools/) sources,
#      using the compile_commands.json of a host configuration (one entry
#      per source file: not a unity build); tools/ without clang-analyzer
#   3. cppcheck on the same sources
# Usage: tools/checks/run_static_checks.sh [BUILD_DIR [--all]]   (default: build)
# Check names and reasons for what is off: docs/static_checks.md
set -uo pipefail

top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
build=${1:-build}
jobs=${AUVPLAN_JOBS:-$(nproc)}
failed=()

if [ ! -f "$build/compile_commands.json" ]; then
  echo "run_static_checks: no $build/compile_commands.json; configure with" >&2
  echo "  cmake -B $build -DCMAKE_EXPORT_COMPILE_COMMANDS=ON" >&2
  exit 2
fi

# Our sources: everything tracked or new under the project folders, no builds.
list_sources() {
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files --cached --others --exclude-standard -- core hal node port_linux tools tests
  else  # an unpacked source tarball
    find core hal node port_linux tools tests -type f 2>/dev/null
  fi
}
mapfile -t all_sources < <(list_sources | grep -E '\.(h|hpp|cc|cpp)$' | sort -u | while read -r f; do [ -f "$f" ] && echo "$f"; done)
# Generated files (first lines say "GENERATED ... do not edit") are checked
# by their generator's up-to-date test, not reformatted behind its back.
mapfile -t format_sources < <(for f in "${all_sources[@]}"; do
  head -n 3 "$f" | grep -qiE 'generated.*do not edit' || echo "$f"; done)
# Translation units clang-tidy and cppcheck look at (headers come in through
# them). tools/firmware is bare-metal: it is not in a host compile database.
# CI (tools/run_tests.sh) checks the vehicle code: core, node, port_linux.
# --all adds the host tools (tools/: about 3 more minutes on 2 cores); the
# tools are checked in CI by -Werror warnings, ASan+UBSan, TSan, libFuzzer.
scope='core|node|port_linux'
[ "${2:-}" = --all ] && scope='core|node|port_linux|tools'
mapfile -t units < <(printf '%s\n' "${all_sources[@]}" |
    grep -E "^($scope)/.*\.(cc|cpp)$" | grep -v '^tools/firmware/' |
    while read -r f; do grep -q "\"file\": \".*/$f\"" "$build/compile_commands.json" && echo "$f"; done)

echo "== clang-format (${#format_sources[@]} files; $((${#all_sources[@]} - ${#format_sources[@]})) generated ones skipped)"
unformatted=()
for f in "${format_sources[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done
if [ "${#unformatted[@]}" -eq 0 ]; then
  echo "clang-format: clean"
else
  for f in "${unformatted[@]}"; do
    echo "not formatted: $f ($(clang-format "$f" | diff "$f" - | grep -c '^[<>]') lines differ)"
  done
  echo "first differences (fix with: clang-format -i FILE):"
  for f in "${unformatted[@]}"; do clang-format "$f" | diff -u "$f" - ; done | head -n 40
  failed+=(clang-format)
fi

# The path-sensitive clang-analyzer checks run on the vehicle code (core,
# node, port_linux); the host tools get every other check. In a tools unit
# the analyzer spends 80 % of clang-tidy's time walking yaml-cpp, JSON and
# NetCDF templates (run.cpp: 39 s with it, 8 s without); the tools run
# under ASan+UBSan, TSan and libFuzzer instead.
tidy_one() {  # tidy_one FILE
  local extra=()
  case $1 in tools/*) extra=(--checks=-clang-analyzer-*) ;; esac
  clang-tidy -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option "${extra[@]}" "$1"
}
export -f tidy_one
export build
echo "== clang-tidy (${#units[@]} translation units, $jobs jobs; clang-analyzer on core, node, port_linux)"
if printf '%s\n' "${units[@]}" |
    xargs -r -P "$jobs" -n 1 bash -c 'tidy_one "$0"' 2>&1 |
    grep -vE '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Error while processing'; \
   [ "${PIPESTATUS[1]}" -eq 0 ]; then
  echo "clang-tidy: clean"
else
  echo "clang-tidy: findings above"
  failed+=(clang-tidy)
fi

echo "== cppcheck"
includes=()
for d in core/include hal/include node/include port_linux/include; do
  [ -d "$d" ] && includes+=(-I "$d")
done
if [ "${#units[@]}" -eq 0 ] ||
   cppcheck --quiet --std=c++17 --language=c++ -j "$jobs" \
     --enable=warning,performance,portability --error-exitcode=1 --inline-suppr \
     --suppressions-list=tools/checks/cppcheck-suppressions.txt \
     --template='{file}:{line}: {severity}: {message} [{id}]' \
     "${includes[@]}" "${units[@]}"; then
  echo "cppcheck: clean"
else
  echo "cppcheck: findings above"
  failed+=(cppcheck)
fi

if [ "${#failed[@]}" -gt 0 ]; then
  echo "static checks FAILED: ${failed[*]}"
  exit 1
fi
echo "static checks passed (clang-format, clang-tidy, cppcheck)"
