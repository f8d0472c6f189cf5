#!/bin/sh
# console_verdict.sh CONSOLE_LOG NAME: prints the lines of NAME in the
# console log of a VM run (run_in_qemu.sh, AUVPLAN_VCAN_CONSOLE_COPY) and
# exits 0 only if one of them is "NAME: verdict PASS".
log=${1:?usage: $0 CONSOLE_LOG NAME}
name=${2:?usage: $0 CONSOLE_LOG NAME}
if [ ! -f "$log" ]; then
  echo "console_verdict: FAIL: no console log $log (did the VM test that writes it run?)"
  exit 1
fi
grep -F "$name: " "$log"
if grep -qxF "$name: verdict PASS" "$log"; then
  exit 0
fi
echo "console_verdict: FAIL: no '$name: verdict PASS' in $log"
exit 1
