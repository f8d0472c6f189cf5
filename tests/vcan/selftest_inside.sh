#!/bin/bash
# selftest_inside.sh SELFTEST_BINARY [IFNAME]
#
# Runs inside the vcan VM (tests/vcan/run_in_qemu.sh) or on any Linux box
# with a CAN interface up. Drives auvplan-can-selftest with cansend/cangen,
# records the bus with `candump -L`, and checks: the hello frames went out,
# the ID filter passed only our extended IDs, every received frame was
# echoed, each receive timestamp equals the kernel's (as candump saw it), and
# controller error frames set error-passive / bus-off (and bus-off blocks
# sending), and the kernel drop counter (SO_RXQ_OVFL) reached rx_overflows.
set -u
bin=$(realpath "${1:?usage: $0 SELFTEST_BINARY [IFNAME]}")
ifname="${2:-vcan0}"
# shellcheck source=tests/vcan/lib.sh
. "$(dirname "$(realpath "$0")")/lib.sh"
vcan_init selftest_inside
dump="$work/candump.log"
self="$work/selftest.log"
vcan_show "auvplan-can-selftest output" "$self"
vcan_show "candump -L $ifname" "$dump" 40

need_cmds cansend candump cangen
[ -x "$bin" ] || fail "$bin is not executable"
ip link show "$ifname" >/dev/null 2>&1 || fail "no interface $ifname"

# candump is ready once it records a probe frame (not in the selftest filter).
candump_start "$ifname" "$dump"

"$bin" "$ifname" --expect 3 --timeout-ms 30000 --error-check --overflow-check >"$self" 2>&1 &
self_pid=$!
vcan_track "$self_pid"
wait_for "$self" '^READY' 300 "$self_pid" || fail "selftest did not become ready"

# Must be filtered out: unknown extended ID, standard ID, remote frame, CAN FD.
cansend "$ifname" 18DA0099#AA
cansend "$ifname" 123#11
cansend "$ifname" 18DA0001#R
cansend "$ifname" 18DA0002##1.0102030405060708090A || true  # FD: vcan0 must have mtu 72
# Must be received and echoed, in this order.
cansend "$ifname" 18DA0001#0102030405060708
cansend "$ifname" 18DA0002#
cansend "$ifname" 18DA0003#DEADBEEF

# Controller error frames (CAN_ERR_FLAG set; vcan passes them through):
# error-passive, bus-off, restarted, back to error-active.
wait_for "$self" '^ERR-READY' 300 "$self_pid" || fail "selftest did not reach the error check"
for e in 20000004#0020000000000000 20000040#0000000000000000 \
         20000100#0000000000000000 20000004#0040000000000000; do
  n=$(grep -c '^ERRSTATE' "$self")
  cansend "$ifname" "$e" || fail "cansend error frame $e failed"
  wait_for "$self" "^ERRSTATE.*error_frames=$((n + 1))\$" 300 "$self_pid" || fail "error frame $e not seen"
done

wait_for "$self" '^FLOOD-READY' 300 "$self_pid" || fail "selftest did not reach the overflow check"
cangen "$ifname" -e -I 18DA0010 -L 8 -D i -g 0 -n 500 || fail "cangen flood failed"
wait_for "$self" '^DRAINED' 300 "$self_pid" || fail "selftest did not drain"
cansend "$ifname" 18DA00FE#CAFE

rc=0
wait "$self_pid" || rc=$?
vcan_untrack "$self_pid"
sleep 0.3  # let candump record the last frames
stop_pid "$dump_pid"

echo "--- auvplan-can-selftest output"
cat "$self"
[ "$rc" = 0 ] || fail "auvplan-can-selftest exited with $rc"
grep -q '^SELFTEST OK' "$self" || fail "no SELFTEST OK line"

# 1. Hello frames on the bus.
for f in 18FEF000#A00055AA 18FEF001#A10155AA 18FEF002#A20255AA; do
  grep -q " $ifname $f\$" "$dump" || fail "hello frame $f not on the bus"
done
# 2. Exactly the three expected frames received, in order.
got=$(grep '^RX ' "$self" | awk '{print $4}' | tr '\n' ' ')
[ "$got" = "18DA0001#0102030405060708 18DA0002# 18DA0003#DEADBEEF " ] ||
  fail "received '$got', expected the three test frames only (filter broken?)"
# 3. Each echoed back with ID + 0x10000.
for f in 18DB0001#0102030405060708 18DB0002# 18DB0003#DEADBEEF; do
  grep -q " $ifname $f\$" "$dump" || fail "echo $f not on the bus"
done
# 4. Kernel timestamps kept: the selftest's stamp equals candump's for the frame.
grep -E '^(RX|MARKER) ' "$self" >"$work/rx.txt"
checked=0
while read -r _ stamp iface frame _; do
  grep -qxF "$stamp $iface $frame" "$dump" ||
    fail "RX $stamp $iface $frame: no candump line with the same kernel timestamp"
  checked=$((checked + 1))
done <"$work/rx.txt"
[ "$checked" -eq 4 ] || fail "compared $checked timestamps, expected 4"
# 5. Error frames drive CanBusState; no sending while bus-off.
got=$(grep '^ERRSTATE' "$self" | sed 's/^ERRSTATE \(.*\) error_frames=.*/\1/' | tr '\n' ';')
want="passive=1 busoff=0 send=ok;passive=1 busoff=1 send=bus off;passive=1 busoff=0 send=ok;passive=0 busoff=0 send=ok;"
[ "$got" = "$want" ] || fail "error-state sequence '$got', expected '$want'"
# 6. Drops counted.
overflows=$(sed -n 's/^OVERFLOWS \([0-9]*\)$/\1/p' "$self")
case "$overflows" in
  "" | 0) fail "rx_overflows not reported (got '$overflows')" ;;
esac
drained=$(sed -n 's/^DRAINED \([0-9]*\)$/\1/p' "$self")
[ $((drained + overflows)) -eq 500 ] ||
  vcan_note "note: drained $drained + dropped $overflows != 500 flood frames"

vcan_note "kernel timestamps match candump; $overflows of 500 flood frames dropped and counted"
pass
