#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run):
#   1. host build (Release) and its CTest suite
#   2. static checks (clang-format, clang-tidy, cppcheck), beside the host ctest
#   3. aarch64 cross build, unit tests under qemu-user (label heavy excluded),
#      and its static auvplan-node through the vcan e2e checks in an arm64
#      VM (vcan_aarch64_node_e2e, qemu-system-aarch64; docs/vcan_testing.md)
#   4. Cortex-M7 bare-metal build, code size and static RAM
#   5. reliability (docs/reliability.md): the unit tests (core, node, port,
#      reliability, fuzz replays and the host tools with the CLI) under
#      ASan+UBSan, the threaded CLI code (`auvplan tune`) under TSan,
#      libFuzzer targets for a bounded time, static stack bounds.
#      Sanitizers halt on the first report (-fno-sanitize-recover=all,
#      halt_on_error, abort_on_error: ASan/UBSan exit by SIGABRT (134), TSan
#      with 66, codes no test expects of the CLI). ASan/LSan and TSan also
#      write each report to <logs>/{asan,tsan}-reports/ and any file there
#      fails the stage, so a report from a child process (the CLI run by a
#      tools test) fails it even if the test ignored the exit code. (UBSan
#      reports go to stderr only: GCC's ASan+UBSan runtime ignores UBSan's
#      log_path.)
# Every stage runs even if an earlier one failed; the exit status is non-zero
# if any failed. Build directories: build/, build-tidy/ (configure only),
# build-aarch64/, build-m7/, build-asan/, build-tsan/, build-fuzz/,
# build-stack/, build-cov/, logs in build-logs/
# (AUVPLAN_BUILD_PREFIX=xyz uses xyz/, xyz-aarch64/, ... instead).
set -uo pipefail

top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
prefix=${AUVPLAN_BUILD_PREFIX:-build}
jobs=${AUVPLAN_JOBS:-2}
logs=$prefix-logs
mkdir -p "$logs"
logs_abs=$(cd "$logs" && pwd)  # sanitizer log_path: tests run in other directories

results=()
failed=0
t_start=$SECONDS
# ccache where the machine keeps one (AUVPLAN_CCACHE=0: never): every stage's
# compiler goes through it; a first run on a fresh machine only fills it.
launcher=()
if [ "${AUVPLAN_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
stage() {  # stage NAME COMMAND...: run, time and record one stage
  local name=$1; shift
  local t0=$SECONDS rc
  echo
  echo "=================== $name"
  "$@"
  rc=$?
  if [ "$rc" -eq 0 ]; then
    results+=("$(printf '%-34s ok      %4ds' "$name" $((SECONDS - t0)))")
  else
    results+=("$(printf '%-34s FAILED  %4ds (exit %d)' "$name" $((SECONDS - t0)) "$rc")")
    failed=1
  fi
  return 0
}

# Unity builds (each target's sources compiled as one unit, 16 at a time):
# GoogleTest, Eigen and the planner templates are parsed and instantiated
# once per target instead of once per file (clean-clone host build 303 s
# before, 247 s after, with more code in it; aarch64 172 -> 120 s).
# Static checks read a separate, configure-only compile database with one
# entry per file ($prefix-tidy).
unity=(-DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16)
configure_build() {  # configure_build DIR CMAKE_ARGS...
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "${unity[@]}" "$@" &&
    cmake --build "$dir" -j "$jobs"
}

run_ctest() {  # run_ctest DIR LOG CTEST_ARGS...: keeps the log for the summary
  local dir=$1 log=$2; shift 2
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 600 "$@" 2>&1 | tee "$log"
  return "${PIPESTATUS[0]}"
}

m7_size() {
  local elf
  elf=$(find "$prefix-m7" -name '*.elf' -type f | sort | head -n 1)
  [ -n "$elf" ] || { echo "no firmware .elf in $prefix-m7"; return 1; }
  echo "Cortex-M7 firmware example (bytes; text = flash, data + bss = static RAM):"
  arm-none-eabi-size --format=berkeley "$elf"
}

static_checks() {  # compile database of the host configuration, one entry per source file
  cmake -S . -B "$prefix-tidy" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    >"$logs/tidy-configure.log" 2>&1 || { cat "$logs/tidy-configure.log"; return 1; }
  tools/checks/run_static_checks.sh "$prefix-tidy"
}

# The static checks run beside the host ctest, at a lower priority: the
# QEMU vcan VMs in that suite run one at a time on one core (224 s of its
# 232 s in the last clean-clone run), so the second core idles for half of it.
declare -A bg_pids=()
background_build() {  # background_build NAME FUNCTION: at nice 19, output in $logs/build-NAME.log
  local name=$1 fn=$2
  (
    renice -n 19 "$BASHPID" >/dev/null 2>&1
    "$fn" >"$logs/build-$name.log" 2>&1
  ) &
  bg_pids[$name]=$!
}
background_wait() {  # background_wait NAME: its exit status, its log printed
  local rc=0
  wait "${bg_pids[$1]}" || rc=$?
  tail -n 40 "$logs/build-$1.log"
  return "$rc"
}
static_in_background() {  # output to a log, printed when it is waited for
  renice -n 10 "$BASHPID" >/dev/null 2>&1
  static_checks >"$logs/static-checks.log" 2>&1
}
static_wait() {
  local rc=0
  wait "$static_pid" || rc=$?
  cat "$logs/static-checks.log"
  return "$rc"
}

# Reliability (docs/reliability.md): sanitizers, fuzzing, static stack bounds.
# AUVPLAN_RELIABILITY=0 skips them; AUVPLAN_FUZZ_SECONDS (default 5) per
# fuzzer. Clean-clone run of this stage alone: 5.4 min on 2 cores (before the
# tools joined the ASan build and the TSan stage was added).
# (GCC's -Wmaybe-uninitialized misfires on <regex> under ASan)
asan_flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -Wno-maybe-uninitialized"
tsan_flags="-fsanitize=thread -fno-sanitize-recover=all -fno-omit-frame-pointer"
fuzz_flags="-g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# -O1: a third of -O3's compile time, and what the sanitizer docs advise
san_build_flags=(-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_C_FLAGS_RELEASE=-O1)
fuzz_build() {  # clang; only the libFuzzer binaries (and the libraries they need), -O1, unity
  CC=clang CXX=clang++ cmake -S . -B "$prefix-fuzz" -DCMAKE_BUILD_TYPE=Release -DAUVPLAN_FUZZ=ON \
    "${launcher[@]}" "${unity[@]}" "${san_build_flags[@]}" \
    "-DCMAKE_CXX_FLAGS=$fuzz_flags" "-DCMAKE_C_FLAGS=$fuzz_flags" &&
    cmake --build "$prefix-fuzz" -j "$jobs" --target fuzzers
}
# The fuzz targets in two halves side by side (each libFuzzer run is one
# process on one core); a half's output is printed when both are done.
fuzz_run() {
  local seconds=${AUVPLAN_FUZZ_SECONDS:-5} rc=0 pid names=() half=() rest=() i
  mapfile -t names < <(tools/checks/run_fuzzers.sh --list)
  for i in "${!names[@]}"; do
    if [ $((i % 2)) -eq 0 ]; then half+=("${names[$i]}"); else rest+=("${names[$i]}"); fi
  done
  tools/checks/run_fuzzers.sh "$prefix-fuzz" "$seconds" "${half[@]}" >"$logs/fuzz-a.log" 2>&1 &
  pid=$!
  tools/checks/run_fuzzers.sh "$prefix-fuzz" "$seconds" "${rest[@]}" >"$logs/fuzz-b.log" 2>&1 || rc=1
  wait "$pid" || rc=1
  cat "$logs/fuzz-a.log" "$logs/fuzz-b.log"
  return "$rc"
}
sanitizer_reports() {  # sanitizer_reports DIR: prints the reports written there; fails if any
  local f n=0
  for f in "$1"/*; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    echo "---- sanitizer report $f"
    head -n 80 "$f"
  done
  [ "$n" -eq 0 ] || { echo "$n sanitizer report file(s) in $1"; return 1; }
}
# Left out under ASan, each for a reason:
#   vcan: boots a QEMU VM (the node code it drives runs here on the fake bus)
#   static: nm checks of release libraries (the sanitizer build has no
#     NDEBUG, so assert() is referenced); host and aarch64 run them
#   install: configures and builds a separate consumer project
#   core.movingai.maze (over 2 min; core.movingai.arena runs the same code)
#   reliability_huge_scenario (yaml-cpp reading 10 MB of obstacles;
#     reliability_bad_input runs every other bad scenario file)
#   core.HeuristicWeightRandom.*, core.SizingRandom.* (50 random maps per
#     mode through the same planner code the core suites run here)
#   paper_tables_check, paper_replan_cells_doc, paper_tune_vs_paper_doc
#     (14 s of CPU in all: Python driving the CLI over ~600 runs; the host
#     stage runs them, and the CLI's own tests run here)
# The other heavy tests and bench_quick take < 20 s each.
asan_ctest() {
  local reports=$logs_abs/asan-reports rc
  rm -rf "$reports" && mkdir -p "$reports"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:log_path=$reports/asan \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:abort_on_error=1 \
    run_ctest "$prefix-asan" "$logs/ctest-asan.log" -LE "vcan|static|install" \
    -E "^(core[.]movingai[.]maze|core[.](HeuristicWeightRandom|SizingRandom)[.].*|reliability_huge_scenario|paper_tables_check|paper_replan_cells_doc|paper_tune_vs_paper_doc)$"
  rc=$?
  sanitizer_reports "$reports" || rc=1
  return "$rc"
}
# TSan: the only code that starts threads is `auvplan tune` (a std::thread
# pool, tools/cli/cmd_tune.cpp); core, node and port_linux have none. Only
# the CLI is built under TSan; the host build's tools_tune (its test binary
# only runs the CLI) drives it through AUVPLAN_TEST_CLI, on 2 threads.
tsan_build() {
  cmake -S . -B "$prefix-tsan" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "${unity[@]}" "${san_build_flags[@]}" \
    "-DCMAKE_CXX_FLAGS=$tsan_flags" "-DCMAKE_C_FLAGS=$tsan_flags" -DAUVPLAN_BUILD_TESTS=OFF &&
    cmake --build "$prefix-tsan" -j "$jobs" --target auvplan
}
stack_check() { tools/checks/check_stack.sh "$prefix-stack"; }
tsan_ctest() {
  local reports=$logs_abs/tsan-reports rc
  rm -rf "$reports" && mkdir -p "$reports"
  AUVPLAN_TEST_CLI=$(cd "$prefix-tsan" && pwd)/tools/cli/auvplan \
    TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:log_path=$reports/tsan \
    run_ctest "$prefix" "$logs/ctest-tsan.log" -L tools -R "^tools_tune$"
  rc=$?
  sanitizer_reports "$reports" || rc=1
  return "$rc"
}
stage "host: configure + build" configure_build "$prefix"
static_in_background &
static_pid=$!
# The TSan, libFuzzer and stack-check builds start here too, at nice 19:
# they take the CPU the VM chain leaves idle (and later gaps: the aarch64
# tests under qemu-user, the fuzz runs), and their stages below wait for
# them (a stage's time is then the wait).
if [ "${AUVPLAN_RELIABILITY:-1}" != 0 ]; then
  background_build tsan tsan_build
  background_build fuzz fuzz_build
  background_build stack stack_check
fi
stage "host: ctest" run_ctest "$prefix" "$logs/ctest-host.log"
stage "static checks (beside ctest)" static_wait
stage "aarch64: configure + build" configure_build "$prefix-aarch64" \
  -DCMAKE_TOOLCHAIN_FILE="$top"/tools/toolchains/aarch64-linux-gnu.cmake -DAUVPLAN_BUILD_TOOLS=OFF
# The cross build's only vcan test is vcan_aarch64_node_e2e (an arm64 VM,
# started first, beside the qemu-user tests on the other core).
stage "aarch64: ctest (qemu-user, arm64 VM)" run_ctest "$prefix-aarch64" "$logs/ctest-aarch64.log" -LE heavy
stage "cortex-m7: configure + build" configure_build "$prefix-m7" \
  -DCMAKE_TOOLCHAIN_FILE="$top"/tools/toolchains/arm-none-eabi-cortex-m7.cmake
stage "cortex-m7: size" m7_size
# The scenario firmware in qemu-system-arm (mps2-an500), its lines compared
# bit for bit with the host build's twin (firmware_m7_matches_host, ~3 s).
stage "cortex-m7: run in qemu-system-arm" tools/firmware/run_m7_qemu.sh ctest "$prefix-m7" "$prefix"

if [ "${AUVPLAN_RELIABILITY:-1}" != 0 ]; then
  stage "asan+ubsan: configure + build" configure_build "$prefix-asan" "${san_build_flags[@]}" \
    "-DCMAKE_CXX_FLAGS=$asan_flags" "-DCMAKE_C_FLAGS=$asan_flags" -DAUVPLAN_SOAK_TICKS=200000 \
    -DAUVPLAN_BUILD_BENCH=OFF
  stage "asan+ubsan: ctest" asan_ctest
  stage "tsan: configure + build (cli, background)" background_wait tsan
  stage "tsan: ctest (tune)" tsan_ctest
  stage "fuzz: configure + build (clang, background)" background_wait fuzz
  stage "fuzz: run" fuzz_run
  stage "stack: -fcallgraph-info check (background)" background_wait stack
  # gcov line/branch figures of core, node, port_linux vs tools/checks/coverage_floors.txt
  stage "coverage: core, node, port_linux" tools/checks/run_coverage.sh "$prefix-cov"
fi

echo
echo "=================== summary"
printf '%s\n' "${results[@]}"
for f in "$logs/ctest-host.log" "$logs/ctest-aarch64.log" "$logs/ctest-asan.log" \
  "$logs/ctest-tsan.log"; do
  [ -f "$f" ] || continue
  line=$(grep -E 'tests passed|No tests were found' "$f" | tail -n 1)
  printf '%-9s %s\n' "$(basename "$f" .log | sed 's/ctest-//'):" "${line:-no ctest summary (see $f)}"
  # a skipped test is a test that did not run: name it
  skipped=$(grep -E '^[[:space:]]*[0-9]+ - .*\((Skipped|Not Run|Disabled)\)' "$f" | sed 's/^[[:space:]]*/  skipped: /')
  [ -z "$skipped" ] || printf '%s\n' "$skipped"
done
total=$((SECONDS - t_start))
printf 'total wall time %dm%02ds (%d s, %s jobs)\n' $((total / 60)) $((total % 60)) "$total" "$jobs"
if [ "$failed" -ne 0 ]; then
  echo "TEST SUITE FAILED"
  exit 1
fi
echo "TEST SUITE PASSED"
