#!/usr/bin/env bash
# Runs the Cortex-M7 scenario firmware in qemu-system-arm (-M mps2-an500)
# and compares its lines with the host twin's, byte for byte.
#   tools/firmware/run_m7_qemu.sh run ELF
#       the firmware's whole output (with its "m7 " measurement lines)
#   tools/firmware/run_m7_qemu.sh compare ELF HOST_TWIN
#       runs both; fails unless the firmware's lines, less the "m7 " ones,
#       equal the host twin's; prints the "m7 " lines. AUVPLAN_FIRMWARE_HOST
#       (environment) overrides HOST_TWIN. A missing twin or qemu-system-arm:
#       exit 77 (CTest: skipped, loudly).
#   tools/firmware/run_m7_qemu.sh ctest M7_BUILD_DIR HOST_BUILD_DIR
#       what tools/run_tests.sh runs: the CTest tests named *m7* of the M7
#       build against HOST_BUILD_DIR's twin; fails (never skips) when the
#       twin, the image or qemu-system-arm is missing.
# qemu runs with -icount shift=0 (one virtual nanosecond per instruction:
# deterministic, and what the firmware's instruction counts rest on), and a
# time limit of AUVPLAN_QEMU_TIMEOUT seconds (default 60).
set -uo pipefail

die() { echo "$0: $*" >&2; exit 1; }
qemu=${QEMU_SYSTEM_ARM:-qemu-system-arm}
limit=${AUVPLAN_QEMU_TIMEOUT:-60}

run_qemu() {  # run_qemu ELF: the semihosting output on stdout (qemu's own default
  # is stderr), qemu's messages on stderr, the firmware's exit status
  timeout --signal=KILL "$limit" "$qemu" -M mps2-an500 -cpu cortex-m7 -nographic -monitor none \
    -serial none -icount shift=0 -chardev stdio,id=semihosting \
    -semihosting-config enable=on,target=native,chardev=semihosting -kernel "$1" </dev/null
}

mode=${1:-}
case "$mode" in
  run)
    [ $# -eq 2 ] || die "usage: $0 run ELF"
    [ -f "$2" ] || die "no such firmware image: $2"
    run_qemu "$2"
    ;;
  compare)
    [ $# -eq 3 ] || die "usage: $0 compare ELF HOST_TWIN"
    elf=$2
    twin=${AUVPLAN_FIRMWARE_HOST:-$3}
    [ -f "$elf" ] || die "no such firmware image: $elf"
    if ! command -v "$qemu" >/dev/null 2>&1; then
      echo "SKIPPED: $qemu not found (Debian: apt-get install qemu-system-arm)"
      exit 77
    fi
    if [ ! -x "$twin" ]; then
      echo "SKIPPED: no host twin at $twin (build the host target auvplan-firmware-host, or"
      echo "         set AUVPLAN_FIRMWARE_HOST to it)"
      exit 77
    fi
    tmp=$(mktemp -d) || exit 1
    trap 'rm -rf "$tmp"' EXIT
    t0=$SECONDS
    run_qemu "$elf" >"$tmp/m7.out" 2>"$tmp/qemu.err"
    m7_rc=$?
    t_m7=$((SECONDS - t0))
    "$twin" >"$tmp/host.out" 2>"$tmp/host.err"
    host_rc=$?
    grep '^m7 ' "$tmp/m7.out"
    echo "qemu-system-arm: exit $m7_rc after ${t_m7}s; host twin: exit $host_rc"
    grep -v '^m7 ' "$tmp/m7.out" >"$tmp/m7.lines"
    fail=0
    if [ "$m7_rc" -ne 0 ]; then
      echo "FAIL: the firmware exited with $m7_rc (1: a plan failed, 3: fault, 4: panic, 137: timeout)"
      sed -n '1,5p' "$tmp/qemu.err"
      fail=1
    fi
    if [ "$host_rc" -ne 0 ]; then
      echo "FAIL: the host twin exited with $host_rc"
      sed -n '1,5p' "$tmp/host.err"
      fail=1
    fi
    if ! cmp -s "$tmp/m7.lines" "$tmp/host.out"; then
      echo "FAIL: the M7 lines differ from the host's (< m7, > host):"
      diff "$tmp/m7.lines" "$tmp/host.out" | head -n 40
      fail=1
    fi
    lines=$(wc -l <"$tmp/host.out")
    if [ "$lines" -lt 10 ]; then
      echo "FAIL: only $lines lines from the host twin"
      fail=1
    fi
    [ "$fail" -eq 0 ] && echo "OK: $lines lines, bit-identical (costs as the hex of the doubles, path hashes)"
    exit "$fail"
    ;;
  ctest)
    [ $# -eq 3 ] || die "usage: $0 ctest M7_BUILD_DIR HOST_BUILD_DIR"
    m7_dir=$(cd "$2" 2>/dev/null && pwd) || die "no M7 build directory $2"
    host_dir=$(cd "$3" 2>/dev/null && pwd) || die "no host build directory $3"
    twin=$host_dir/tools/firmware/host/auvplan-firmware-host
    [ -x "$twin" ] || die "no host twin $twin (the host build makes it)"
    [ -f "$m7_dir/tools/firmware/auvplan-m7-scenarios.elf" ] || die "no M7 image in $m7_dir"
    command -v "$qemu" >/dev/null 2>&1 || die "$qemu not found (tools/packages.txt: qemu-system-arm)"
    AUVPLAN_FIRMWARE_HOST=$twin ctest --test-dir "$m7_dir" --output-on-failure --no-tests=error -R m7
    ;;
  *)
    die "usage: $0 run ELF | compare ELF HOST_TWIN | ctest M7_BUILD_DIR HOST_BUILD_DIR"
    ;;
esac
