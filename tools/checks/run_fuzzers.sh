#!/usr/bin/env bash
# Runs every libFuzzer binary of a build configured with -DAUVPLAN_FUZZ=ON
# (docs/reliability.md) for a bounded time each, starting from the committed
# seeds (tests/fuzz/corpus/<name>/, never modified: new inputs go to a work
# copy) plus the crash regressions (tests/fuzz/regressions/<name>/).
#   tools/checks/run_fuzzers.sh BUILD_DIR [SECONDS_EACH] [NAME...]
# SECONDS_EACH defaults to AUVPLAN_FUZZ_SECONDS or 25. A crash, leak,
# timeout (> 10 s per input) or out-of-memory fails the run; the input is
# kept in BUILD_DIR/fuzz-work/<name>/artifacts/ — add it to
# tests/fuzz/regressions/<name>/ with the fix. Prints one line per target:
# executions, rate, corpus size and coverage.
#
#   tools/checks/run_fuzzers.sh --list   prints the target names, one per line
#
# Long campaign (not in CI; docs/reliability.md):
#   tools/checks/run_fuzzers.sh --long MINUTES BUILD_DIR [NAME...]
# runs the targets one after the other under `nice -n 10`, MINUTES each, in
# a work corpus kept across campaigns (BUILD_DIR/fuzz-long/<name>/corpus):
# seeds and regressions are merged into it first (-merge=1), the campaign
# adds to it, and at the end it is minimised (-merge=1 into a fresh
# directory that replaces it). tests/fuzz/corpus is never written. Prints
# per target: executions, CPU seconds, coverage (cov) and features (ft)
# before and after, corpus size, findings.
set -uo pipefail

top=$(cd "$(dirname "$0")/../.." && pwd)
all_names=(can_decode node_frames node_map planner scenario movingai current_import)

fuzz_env() {
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
}

# last "cov: N ft: M" of a libFuzzer log -> "N M"
fuzz_cov_ft() {
  grep -E '^#[0-9]+.*cov: [0-9]+ ft: [0-9]+' "$1" | tail -n 1 |
    sed -E 's/.*cov: ([0-9]+) ft: ([0-9]+).*/\1 \2/'
}

long_campaign() {
  local minutes=${1:?usage: $0 --long MINUTES BUILD_DIR [NAME...]}
  local build=${2:?usage: $0 --long MINUTES BUILD_DIR [NAME...]}
  shift 2
  local names=("$@")
  [ ${#names[@]} -eq 0 ] && names=("${all_names[@]}")
  case $minutes in '' | *[!0-9]*) echo "run_fuzzers: --long MINUTES must be a whole number, got '$minutes'" >&2; return 2 ;; esac
  fuzz_env
  local failed=0 summary=() name bin dir seeds dict common rc before after cpu execs units finds
  local TIMEFORMAT='%U %S'
  for name in "${names[@]}"; do
    bin=$build/tests/fuzz/fuzz_$name
    if [ ! -x "$bin" ]; then
      echo "run_fuzzers: $bin not built (configure with -DAUVPLAN_FUZZ=ON, build target fuzzers)"
      failed=1
      continue
    fi
    dir=$build/fuzz-long/$name
    rm -rf "$dir/artifacts"  # findings of this campaign only (an earlier one's were reported)
    mkdir -p "$dir/corpus" "$dir/artifacts"
    seeds=("$top/tests/fuzz/corpus/$name")
    [ -d "$top/tests/fuzz/regressions/$name" ] && seeds+=("$top/tests/fuzz/regressions/$name")
    dict=()
    [ -f "$top/tests/fuzz/dict/$name.dict" ] && dict=(-dict="$top/tests/fuzz/dict/$name.dict")
    common=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=4096 -max_len=8192
      -artifact_prefix="$dir/artifacts/")
    echo "=== fuzz_$name: ${minutes} min ($(date -u +%H:%M:%SZ))"
    # 1. merge the seeds and regressions into the kept work corpus
    nice -n 10 "$bin" -merge=1 "${common[@]}" "$dir/corpus" "${seeds[@]}" >"$dir/merge.log" 2>&1
    before=$(fuzz_cov_ft "$dir/merge.log")
    # 2. the campaign; CPU seconds of the fuzzer (user + system)
    cpu=$({ time nice -n 10 "$bin" "${common[@]}" "${dict[@]}" -max_total_time=$((minutes * 60)) \
      -print_final_stats=1 "$dir/corpus" >"$dir/log" 2>&1; } 2>&1)
    rc=$(grep -cE '^==[0-9]+==ERROR|^SUMMARY: |Test unit written|fuzz invariant' "$dir/log")
    execs=$(grep -E '^stat::number_of_executed_units' "$dir/log" | awk '{print $2}')
    after=$(fuzz_cov_ft "$dir/log")
    # 3. minimise: a fresh merge keeps one input per new feature
    rm -rf "$dir/min"
    mkdir -p "$dir/min"
    nice -n 10 "$bin" -merge=1 "${common[@]}" "$dir/min" "$dir/corpus" >"$dir/minimise.log" 2>&1 &&
      rm -rf "$dir/corpus" && mv "$dir/min" "$dir/corpus"
    units=$(find "$dir/corpus" -type f | wc -l)
    finds=$(find "$dir/artifacts" -type f | wc -l)
    summary+=("$(printf '%-15s %11s execs  cpu %7s s  cov/ft %13s -> %-13s corpus %5s  findings %s' \
      "$name" "${execs:-?}" "$(echo "$cpu" | tail -n 1 | awk '{printf "%.0f", $1 + $2}')" \
      "${before// //}" "${after// //}" "$units" "$finds")")
    if [ "$rc" -ne 0 ] || [ "$finds" -ne 0 ]; then
      failed=1
      grep -E 'ERROR|SUMMARY|fuzz invariant|Test unit written' "$dir/log" | head -n 12
    fi
  done
  echo
  echo "fuzz campaign (${minutes} min each, $(date -u +%Y-%m-%d)):"
  printf '  %s\n' "${summary[@]}"
  return "$failed"
}

if [ "${1:-}" = --list ]; then
  printf '%s\n' "${all_names[@]}"
  exit 0
fi
if [ "${1:-}" = --long ]; then
  shift
  long_campaign "$@"
  exit $?
fi

build=${1:?usage: $0 BUILD_DIR [SECONDS_EACH] [NAME...] | --long MINUTES BUILD_DIR [NAME...]}
seconds=${2:-${AUVPLAN_FUZZ_SECONDS:-25}}
shift $(($# >= 2 ? 2 : $#))
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  names=("${all_names[@]}")
fi
work=$build/fuzz-work
mkdir -p "$work"
fuzz_env

failed=0
summary=()
for name in "${names[@]}"; do
  bin=$build/tests/fuzz/fuzz_$name
  if [ ! -x "$bin" ]; then
    echo "run_fuzzers: $bin not built (configure with -DAUVPLAN_FUZZ=ON, build target fuzzers)"
    failed=1
    continue
  fi
  dir=$work/$name
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  seeds=("$top/tests/fuzz/corpus/$name")
  [ -d "$top/tests/fuzz/regressions/$name" ] && seeds+=("$top/tests/fuzz/regressions/$name")
  dict=()
  [ -f "$top/tests/fuzz/dict/$name.dict" ] && dict=(-dict="$top/tests/fuzz/dict/$name.dict")
  echo "=== fuzz_$name: ${seconds}s"
  "$bin" "$dir/corpus" "${seeds[@]}" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=4096 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/" >"$dir/log" 2>&1
  rc=$?
  execs=$(grep -E '^stat::number_of_executed_units' "$dir/log" | awk '{print $2}')
  rate=$(grep -E '^stat::average_exec_per_sec' "$dir/log" | awk '{print $2}')
  cov=$(grep -E '#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$dir/log" | tail -n 1 | sed -E 's/.*cov: ([0-9]+).*/\1/')
  units=$(find "$dir/corpus" -type f | wc -l)
  line=$(printf '%-16s %10s execs %8s/s  corpus %5s  cov %6s  ' "$name" "${execs:-?}" "${rate:-?}" "$units" "${cov:-?}")
  if [ "$rc" -ne 0 ]; then
    line+="FAILED (exit $rc, see $dir/log)"
    failed=1
    grep -E 'ERROR|SUMMARY|fuzz invariant|panic|Test unit written' "$dir/log" | head -n 12
  else
    line+="ok"
  fi
  summary+=("$line")
done
echo
echo "fuzz summary (${seconds}s each):"
printf '  %s\n' "${summary[@]}"
exit "$failed"
