#!/bin/bash
# sim_mission_inside.sh NODE_BINARY SIM_BINARY MISSION.json [IFNAME [PUBLISH]]
#
# One mission on IFNAME (docs/sim.md): auvplan-node and auvplan-sim with the
# same scenario, whose obstacles the node does not know (sensor prior none);
# the sim's sonar reports them as it flies the node's plans. Passes only if
# auvplan-sim exits 0 (arrived; it checks every sub-step against the truth
# map) within its time bound, and the node then stops cleanly on SIGINT.
# PUBLISH: the node's --publish mode, waypoints (default) or cells.
# node_e2e_inside.sh calls it after its own checks (same VM, no new boot).
set -u
node_bin=$(realpath "${1:?usage: $0 NODE_BINARY SIM_BINARY MISSION [IFNAME]}")
sim_bin=$(realpath "${2:?usage: $0 NODE_BINARY SIM_BINARY MISSION [IFNAME]}")
mission=$(realpath "${3:?usage: $0 NODE_BINARY SIM_BINARY MISSION [IFNAME]}")
ifname="${4:-vcan0}"
publish="${5:-waypoints}"
here=$(dirname "$(realpath "$0")")
# shellcheck source=tests/vcan/lib.sh
. "$here/lib.sh"
vcan_init sim_mission_inside
nodelog="$work/node.log"
simlog="$work/sim.log"
vcan_show "auvplan-node stderr" "$nodelog"
vcan_show "auvplan-sim output" "$simlog"

[ -x "$node_bin" ] || fail "$node_bin is not executable"
[ -x "$sim_bin" ] || fail "$sim_bin is not executable"
ip link show "$ifname" >/dev/null 2>&1 || fail "no interface $ifname"

vcan_note "mission $(basename "$mission") on $ifname, node publishing $publish"
"$node_bin" --can "$ifname" --scenario "$mission" --tick-ms 10 --publish "$publish" \
  >"$nodelog" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
# 10 simulated seconds per wall second; the sim gives up after 25 wall
# seconds by itself, timeout(1) is the backstop
sim_rc=0
timeout 40 "$sim_bin" --can "$ifname" --scenario "$mission" --speedup 10 --timeout-s 25 \
  >"$simlog" 2>&1 || sim_rc=$?
node_rc=0
stop_pid "$node_pid" INT || node_rc=$?
[ "$sim_rc" = 0 ] || fail "auvplan-sim exited with $sim_rc (the vehicle did not arrive)"
[ "$node_rc" = 0 ] || fail "auvplan-node exited with $node_rc after SIGINT"
arrived=$(grep '^auvplan-sim: arrived' "$simlog") || fail "no arrival line from auvplan-sim"
grep -Eq ' [1-9][0-9]* obstacle cells reported' "$simlog" || fail "no obstacle was discovered"
echo "--- auvplan-node stderr"
cat "$nodelog"
vcan_note "MISSION PASSED: $arrived"
pass
