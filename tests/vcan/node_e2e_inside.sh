#!/bin/bash
# node_e2e_inside.sh NODE_BINARY SCENARIO.json [IFNAME [SIM_BINARY MISSION.json|- -
#                   [SOAK_SECONDS [SOAK_MAP [NODE_INPUT]]]]]
#
# Runs inside the vcan VM (tests/vcan/run_in_qemu.sh) or on any Linux box
# with a CAN interface up. Starts auvplan-node on IFNAME with the scenario,
# records the bus with `candump -L`, drives the node with cansend (goal,
# vehicle positions at 2 Hz, malformed frames, an obstacle report on the
# current path), runs a python-can client round trip, stops the node with
# SIGINT, and checks the log with node_e2e_check.py (plans, waypoints,
# avoidance, heartbeat rate, malformed count, obstacle-to-plan latency).
# With SIM_BINARY and MISSION (not "-") it then runs one node + sim mission
# in the same VM (sim_mission_inside.sh); then a soak of SOAK_SECONDS
# (default 20) under a cangen flood, checked by node_soak_check.py (RSS
# flat, counters moving, plans coming); the soak's node loads SOAK_MAP
# (default SCENARIO), e.g. the scenario's node map (docs/node.md, "Node
# maps"), recognised by its magic; if SOAK_MAP is a node map M.avnm with
# M.plan beside it, the soak's first plan on the bus must be that plan, bit
# for bit. NODE_INPUT (default SCENARIO; the checks always read SCENARIO)
# is what the first node loads: the scenario's node map for a node built
# without the scenario reader (the aarch64 build). In the aarch64 VM
# (no Python in the guest: vcan_python in lib.sh) the python-can client
# round trip is left out and the checks run on the host afterwards. Each
# part runs whatever the one before said; the script fails if any failed.
set -u
bin=$(realpath "${1:?usage: $0 NODE_BINARY SCENARIO [IFNAME]}")
scenario=$(realpath "${2:?usage: $0 NODE_BINARY SCENARIO [IFNAME]}")
ifname="${3:-vcan0}"
sim_bin="${4:-}"
mission="${5:-}"
here=$(dirname "$(realpath "$0")")
dbc="$here/../../tools/can/auvplan.dbc"
python=/usr/bin/python3  # Debian's, with python3-can
node_input=$(realpath "${8:-$scenario}")
# shellcheck source=tests/vcan/lib.sh
. "$here/lib.sh"
vcan_init node_e2e_inside
dump="$work/candump.log"
nodelog="$work/node.log"
vcan_show "auvplan-node stderr" "$nodelog"
vcan_show "candump -L $ifname" "$dump" 60

need_cmds cansend candump
[ -x "$bin" ] || fail "$bin is not executable"
if vcan_has_python; then
  [ -x "$python" ] || fail "$python not found"
  "$python" -c "import can" 2>/dev/null || fail "python3-can is not installed for $python"
fi
ip link show "$ifname" >/dev/null 2>&1 || fail "no interface $ifname"

# Route of the test (cells). Frames below are these values encoded by hand
# from tools/can/auvplan.dbc (Intel order, counter in the top nibble).
goal=17,10,2           # Goal               18A00013#1128200000000000
vehicle=2,10,2         # VehiclePosition    18A00011#02282000000000c0 (c = counter)
obstacle=9,5,0,10,15,5 # ObstacleReport appear (9,5,0)..(10,15,5): 18A00012#0914004081070A00
malformed=3

candump_start "$ifname" "$dump"  # the probe frame is not one the node listens to

"$bin" --can "$ifname" --scenario "$node_input" --tick-ms 10 >"$nodelog" 2>&1 &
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
if vcan_has_python; then
  vcan_note "python-can client round trip"
  "$python" "$here/node_e2e_client.py" "$ifname" 15,3,1 3,12,1 10 || fail "python-can client round trip"
  sleep 1.2
else
  vcan_note "no Python in this VM: python-can client round trip left out"
fi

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
vcan_python "$here/node_e2e_check.py" "$dbc" "$scenario" "$work/main.log" \
  --goal "$goal" --vehicle "$vehicle" --obstacle "$obstacle" --malformed "$malformed" ||
  checker_rc=$?
mission_rc=0
if [ -n "$sim_bin" ] && [ "$sim_bin" != - ]; then
  "$here/sim_mission_inside.sh" "$bin" "$sim_bin" "${mission:?MISSION must follow SIM_BINARY}" \
    "$ifname" || mission_rc=$?
fi

# ---- soak (node_soak_check.py): a fresh node under a cangen flood for
# SOAK_S seconds (6th argument; default 20, 60 in CI, 600 by hand: docs/
# vcan_testing.md), the Goal switched every 1.5 s so that plans keep coming.
# VmRSS/RssAnon sampled from /proc at each Goal switch (shell builtins only).
soak_s="${6:-20}"
soak_map=$(realpath "${7:-$scenario}")
soak_ref=()  # the map's --plan-once line: plan 1 on the bus must match it
[ "${soak_map%.avnm}" = "$soak_map" ] || [ ! -f "${soak_map%.avnm}.plan" ] ||
  soak_ref=("${soak_map%.avnm}.plan")
soak_dump="$work/soak_candump.log"
soak_log="$work/soak_node.log"
soak_mem="$work/soak_mem.txt"
vcan_show "auvplan-node stderr (soak)" "$soak_log"
vcan_show "soak memory samples" "$soak_mem"
vcan_note "soak: ${soak_s}s under a cangen flood"
need_cmds cangen timeout
candump_start "$ifname,18A00020:1FFFFFF0,18A00013:1FFFFFFF,18DA0F00:1FFFFF00" "$soak_dump"
"$bin" --can "$ifname" --scenario "$soak_map" --tick-ms 10 --stale-ms 3600000 >"$soak_log" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
wait_for "$soak_log" "node: plan 1," 300 "$node_pid" || fail "soak: no first plan"
sleep 0.3  # its waypoints go out before the flood
for args in "-e -I 18A00012 -L 8 -D 0E00002083040A04" "-e -I 18A00010 -L r -D r" \
  "-e -I 18A00011 -L r -D r" "-e -I i -L r -D r" "-I r -L r -D r"; do
  # shellcheck disable=SC2086  # word splitting of the cangen options is meant
  timeout "$soak_s" cangen "$ifname" $args -g 2 &
  vcan_track "$!"
done
goals=(12484000000000 11282000000000)  # (18,18,4), (17,10,2); the counter nibble follows
t_end=$(($(date +%s) + soak_s))
k=0
next_mem=0
while [ "$(date +%s)" -lt "$t_end" ]; do
  cansend "$ifname" "$(printf "18A00013#%s%X0" "${goals[$((k % 2))]}" $((k % 16)))" || fail "soak: cansend"
  k=$((k + 1))
  kill -0 "$node_pid" 2>/dev/null || fail "soak: auvplan-node died"
  if [ "$SECONDS" -ge "$next_mem" ]; then
    next_mem=$((SECONDS + 1))
    line="t=$SECONDS"
    while read -r key value _; do
      case "$key" in VmRSS: | RssAnon: | VmHWM:) line="$line ${key%:}=$value" ;; esac
    done <"/proc/$node_pid/status"
    echo "$line" >>"$soak_mem"
  fi
  sleep 1.5
done
sleep 1  # the flood ends with its timeouts
node_rc=0
stop_pid "$node_pid" INT || node_rc=$?
[ "$node_rc" = 0 ] || fail "soak: auvplan-node exited with $node_rc after SIGINT"
sleep 0.2
stop_pid "$dump_pid"
grep 'stopped by signal' "$soak_log"
vcan_python "$here/node_soak_check.py" "$dbc" "$soak_dump" "$soak_mem" "$soak_s" "${soak_ref[@]}" ||
  fail "soak checker"
[ "$checker_rc" = 0 ] || fail "checker"
[ "$mission_rc" = 0 ] || fail "mission (sim_mission_inside.sh)"
pass
