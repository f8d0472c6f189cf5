#!/bin/bash
# qemu_user_can_probe_inside.sh PROBE_X86_64 PROBE_AARCH64 [IFNAME]
#
# Runs inside the vcan VM (run_in_qemu.sh): the SocketCAN probe
# (qemu_user_can_probe.c) natively and, built for aarch64 and linked
# statically, under qemu-aarch64-static, with qemu's log of unsupported calls.
# Build and run (docs/vcan_testing.md, "An aarch64 node in the VM"):
#   gcc -O1 -o build/probe_x86 tests/vcan/qemu_user_can_probe.c
#   aarch64-linux-gnu-gcc -O1 -static -o build/probe_a64 tests/vcan/qemu_user_can_probe.c
#   tests/vcan/run_in_qemu.sh build tests/vcan/qemu_user_can_probe_inside.sh \
#     build/probe_x86 build/probe_a64
set -u
native=${1:?usage: $0 PROBE_X86_64 PROBE_AARCH64 [IFNAME]}
cross=${2:?usage: $0 PROBE_X86_64 PROBE_AARCH64 [IFNAME]}
ifname=${3:-vcan0}
echo "=== native: $native"
"$native" "$ifname"
echo "=== $(qemu-aarch64-static --version | head -n 1): $cross"
qemu-aarch64-static -d unimp -D /tmp/qemu-unimp.log "$cross" "$ifname"
echo "=== qemu -d unimp"
cat /tmp/qemu-unimp.log
