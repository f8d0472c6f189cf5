#!/bin/bash
# node_e2e_inside.sh NODE_BINARY SCENARIO.json [IFNAME [SIM_BINARY MISSION.json]]
#
# Runs inside the vcan VM (tests/vcan/run_in_qemu.sh) or on any Linux box
# with a CAN interface up. Starts auvplan-node on IFNAME with the scenario,
# records the bus with `candump -L`, drives the node with cansend (goal,
# vehicle positions at 2 Hz, malformed frames, an obstacle report on the
# current path), runs a python-can client round trip, stops the node with
# SIGINT, and checks the log with node_e2e_check.py (plans, waypoints,
# avoidance, heartbeat rate, malformed count, obstacle-to-plan latency).
# With SIM_BINARY and MISSION it then runs one node + sim mission in the
# same VM (sim_mission_inside.sh), whatever the checker said, and fails if
# either failed.
set -u
bin=$(realpath "${1:?usage: $0 NODE_BINARY SCENARIO [IFNAME]}")
scenario=$(realpath "${2:?usage: $0 NODE_BINARY SCENARIO [IFNAME]}")
ifname="${3:-vcan0}"
sim_bin="${4:-}"
mission="${5:-}"
here=$(dirname "$(realpath "$0")")
dbc="$here/../../tools/can/auvplan.dbc"
python=/usr/bin/python3  # Debian's, with python3-can
# shellcheck source=tests/vcan/lib.sh
. "$here/lib.sh"
vcan_init node_e2e_inside
dump="$work/candump.log"
nodelog="$work/node.log"
vcan_show "auvplan-node stderr" "$nodelog"
vcan_show "candump -L $ifname" "$dump" 60

need_cmds cansend candump
[ -x "$bin" ] || fail "$bin is not executable"
[ -x "$python" ] || fail "$python not found"
"$python" -c "import can" 2>/dev/null || fail "python3-can is not installed for $python"
ip link show "$ifname" >/dev/null 2>&1 || fail "no interface $ifname"

# Route of the test (cells). Frames below are these values encoded by hand
# from tools/can/auvplan.dbc (Intel order, counter in the top nibble).
goal=17,10,2           # Goal               18A00013#1128200000000000
vehicle=2,10,2         # VehiclePosition    18A00011#02282000000000c0 (c = counter)
obstacle=9,5,0,10,15,5 # ObstacleReport appear (9,5,0)..(10,15,5): 18A00012#0914004081070A00
malformed=3

candump_start "$ifname" "$dump"  # the probe frame is not one the node listens to

"$bin" --can "$ifname" --scenario "$scenario" --tick-ms 10 >"$nodelog" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
# the first heartbeat goes out on the first tick
wait_for "$dump" ' 18A00020#' 100 "$node_pid" || fail "no heartbeat from auvplan-node (exited early?)"

cansend "$ifname" 18A00013#1128200000000000  # Goal (17,10,2)
( c=0
  while true; do  # VehiclePosition (2,10,2) at 2 Hz, rolling counter 0..15
    cansend "$ifname" "$(printf '18A00011#02282000000000%X0' $((c % 16)))"
    c=$((c + 1))
    sleep 0.5
  done ) &
pos_pid=$!
vcan_track "$pos_pid"
sleep 2.5

# Malformed: Goal with DLC 3, Command with type 9 (not in the VAL_ table),
# ObstacleReport with Action 3. Each must be counted and never acted on.
cansend "$ifname" 18A00013#112820
cansend "$ifname" 18A00010#0900000000000000
cansend "$ifname" 18A00012#000000000000000C
sleep 0.5

cansend "$ifname" 18A00012#0914004081070A00  # the wall across the path
sleep 3

stop_pid "$pos_pid"
sleep 0.3
vcan_note "python-can client round trip"
"$python" "$here/node_e2e_client.py" "$ifname" 15,3,1 3,12,1 10 || fail "python-can client round trip"
sleep 1.2

node_rc=0
stop_pid "$node_pid" INT || node_rc=$?
[ "$node_rc" = 0 ] || fail "auvplan-node exited with $node_rc after SIGINT"
sleep 0.2
stop_pid "$dump_pid"

echo "--- auvplan-node stderr"
cat "$nodelog"
# The checker looks only at the window before the python client took over.
client_t=$(grep -n ' 18A00013#0F0C100000000000' "$dump" | head -n 1 | cut -d: -f1)
if [ -n "$client_t" ]; then
  head -n $((client_t - 1)) "$dump" >"$work/main.log"
else
  cp "$dump" "$work/main.log"
fi
checker_rc=0
"$python" "$here/node_e2e_check.py" "$dbc" "$scenario" "$work/main.log" \
  --goal "$goal" --vehicle "$vehicle" --obstacle "$obstacle" --malformed "$malformed" ||
  checker_rc=$?
mission_rc=0
if [ -n "$sim_bin" ]; then
  "$here/sim_mission_inside.sh" "$bin" "$sim_bin" "${mission:?MISSION must follow SIM_BINARY}" \
    "$ifname" || mission_rc=$?
fi
[ "$checker_rc" = 0 ] || fail "checker"
[ "$mission_rc" = 0 ] || fail "mission (sim_mission_inside.sh)"
pass
