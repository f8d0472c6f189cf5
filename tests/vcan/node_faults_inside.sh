#!/bin/bash
# node_faults_inside.sh NODE_BINARY SCENARIO.json [IFNAME [NODE_INPUT]]
#
# Kernel-level faults against the real auvplan-node daemon (runs inside the
# vcan VM, tests/vcan/run_in_qemu.sh, or on a Linux box with CAN as root).
# Records the node's frames, phase markers (18DA0F01#NN), Goal frames and
# error frames with candump -L, samples /proc/PID/{status,stat}, and hands
# everything to node_faults_check.py:
#   1. flood: cangen at -g 0 (valid IDs with garbage payloads, expensive
#      valid obstacle boxes, foreign extended and standard IDs) while the
#      node plans a new goal; then a new obstacle and a new goal;
#   2. TX refused (ENOBUFS): a prio qdisc with a CAN-ID filter sends the
#      node's IDs (0x18A0002x) to a pfifo of limit 0, so every send of the
#      node gets ENOBUFS while the test can still talk to it; then a tbf
#      (8 kbit/s) in that band: a plan published through a trickle;
#   3. controller error frames: error-passive, bus-off (its restart frame
#      lost: the port's probe ends it), a late restarted, active;
#   4. restart: SIGKILL in the middle of a publication, a new process with
#      the same boot counter, SIGTERM in the middle of a publication
#      (node_restart_check.py, the CTest vcan_node_restart).
# NODE_INPUT (default SCENARIO; the checkers always read SCENARIO) is what
# the nodes load, e.g. the scenario's node map for the aarch64 build. In the
# aarch64 VM the checkers run on the host afterwards (vcan_python, lib.sh).
set -u
bin=$(realpath "${1:?usage: $0 NODE_BINARY SCENARIO [IFNAME]}")
scenario=$(realpath "${2:?usage: $0 NODE_BINARY SCENARIO [IFNAME]}")
ifname="${3:-vcan0}"
here=$(dirname "$(realpath "$0")")
dbc="$here/../../tools/can/auvplan.dbc"
node_input=$(realpath "${4:-$scenario}")
# shellcheck source=tests/vcan/lib.sh
. "$here/lib.sh"
vcan_init node_faults_inside
dump="$work/candump.log"
nodelog="$work/node1.log"
nodelog2="$work/node2.log"
facts="$work/facts.txt"
vcan_show "auvplan-node stderr (run 1)" "$nodelog"
vcan_show "auvplan-node stderr (run 2)" "$nodelog2"
vcan_show "facts" "$facts"
vcan_show "candump -L $ifname" "$dump" 80

need_cmds cansend candump cangen tc
[ -x "$bin" ] || fail "$bin is not executable"
vcan_has_python && { [ -x /usr/bin/python3 ] || fail "/usr/bin/python3 not found"; }
ip link show "$ifname" >/dev/null 2>&1 || fail "no interface $ifname"
t_start=$(date +%s%N)

# Node options: a small expansion budget so that a search spans many ticks
# (the flood hits a node that is planning); no stale timeout in the way.
tick_ms=10
max_rx=32
node_args=(--can "$ifname" --scenario "$node_input" --tick-ms "$tick_ms" --max-expansions 200
           --max-rx "$max_rx" --stale-ms 600000)
node_pid=""

fact() { echo "$1=$2" >>"$facts"; }
marker() { cansend "$ifname" "18DA0F01#$1" || fail "cansend marker $1"; }
send() { cansend "$ifname" "$1" || fail "cansend $1"; }
# mem LABEL: VmRSS, VmHWM, RssAnon, RssFile (kB) of the node. Builtins only
# (no fork), so that it runs on time while cangen floods the one vCPU.
# The file is read whole (mapfile) and the four keys must all be there: a
# line-by-line read under the flood once came back without RssAnon (CI,
# loaded host); a short read is retried, at most 5 times.
mem() {
  local try line key value rest n lines=()
  for try in 1 2 3 4 5; do
    [ -r "/proc/$node_pid/status" ] || fail "auvplan-node is gone ($1)"
    mapfile -t lines <"/proc/$node_pid/status"
    n=0
    for line in "${lines[@]}"; do
      read -r key value rest <<<"$line"
      case "$key" in VmRSS: | VmHWM: | RssAnon: | RssFile:) n=$((n + 1)) ;; esac
    done
    [ "$n" -eq 4 ] && break
  done
  [ "$n" -eq 4 ] || fail "mem $1: /proc/$node_pid/status lacks VmRSS, VmHWM, RssAnon or RssFile after 5 reads"
  for line in "${lines[@]}"; do
    read -r key value rest <<<"$line"
    case "$key" in
      VmRSS: | VmHWM: | RssAnon: | RssFile:) fact "mem_${1}_${key%:}" "$value" ;;
    esac
  done
}
# cpu: utime + stime of the node, in clock ticks
cpu() { sed 's/^.*) //' "/proc/$node_pid/stat" | awk '{print $12 + $13}'; }
alive() { kill -0 "$node_pid" 2>/dev/null || fail "auvplan-node died ($1)"; }
wait_plan() {  # wait_plan LOG N TENTHS: the node logged "node: plan N,"
  wait_for "$1" "node: plan $2," "$3" "$node_pid" || fail "no 'node: plan $2' in the node log ($4)"
}
tx_packets() { cat "/sys/class/net/$ifname/statistics/tx_packets"; }
# qdisc_drops HANDLE: "dropped N" of the qdisc with that handle (10: = band 1).
# Read after unfilter: the node's frames no longer reach band 1, so the
# count is final and can be compared with the node's own.
qdisc_drops() {
  tc -s qdisc show dev "$ifname" | awk -v h="$1" '
    $1 == "qdisc" { cur = $3 }
    cur == h && /dropped/ { sub(",", "", $7); print $7; exit }'
}
# The node's frames (0x18A00020-2F) go to band 1:1, everything else to 1:2.
block_node_tx() {  # block_node_tx QDISC-SPEC...: the child qdisc of band 1:1
  blocked=1
  if ! { tc qdisc add dev "$ifname" root handle 1: prio bands 2 priomap 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 &&
    tc qdisc add dev "$ifname" parent 1:2 handle 20: pfifo limit 1000 &&
    tc qdisc add dev "$ifname" parent 1:1 handle 10: "$@" &&
    tc filter add dev "$ifname" parent 1: basic match 'canid(eff 0x18A00020:0x1FFFFFF0)' classid 1:1; }; then
    fail "tc: cannot set up the qdisc (modules sch_prio, cls_basic, em_canid, sch_$1 missing?)"
  fi
}
unfilter() { tc filter del dev "$ifname" parent 1: || fail "tc filter del"; }
unblock() {
  blocked=0
  tc qdisc del dev "$ifname" root || fail "tc qdisc del"
}
# On a failure while the qdisc is in place, do not leave the interface so.
blocked=0
# shellcheck disable=SC2317  # called by lib.sh at exit
unblock_at_exit() { [ "$blocked" = 1 ] && tc qdisc del dev "$ifname" root 2>/dev/null; }
vcan_at_exit unblock_at_exit

# Node frames, markers/probe, Goal frames (not flooded) and error frames.
candump_start "$ifname,18A00020:1FFFFFF0,18DA0F00:1FFFFF00,18A00013:1FFFFFFF,#FFFFFFFF" "$dump"

# ---- run 1: flood, recovery, TX refused ---------------------------------------
"$bin" "${node_args[@]}" >"$nodelog" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
wait_plan "$nodelog" 1 300 "start-up"
sleep 0.5
c0=$(cpu)
t0=$(date +%s%N)
sleep 2
fact cpu_idle_ticks $(($(cpu) - c0))
fact cpu_idle_ms $((($(date +%s%N) - t0) / 1000000))
mem before

# 1. Flood, while the node plans a new goal G1 (37,35,3).
fact tick_ms "$tick_ms"
fact max_rx "$max_rx"
c0=$(cpu)
t0=$(date +%s%N)
tx0=$(tx_packets)
marker 01
send 18A00013#258C300000000000
flood_pids=""
# Each cangen runs flood_s seconds (timeout), so the flood's length does not
# depend on how fast this script gets the CPU back.
flood_s=4
flood() {
  timeout "$flood_s" cangen "$ifname" "$@" -g 0 &
  flood_pids="$flood_pids $!"
  vcan_track "$!"
}
flood -e -I 18A00012 -L 8 -D 0E00002083040A04  # clear (14,0,0)-(25,9,5): valid, no-op, expensive
flood -e -I 18A00011 -L 8 -D r                 # VehiclePosition, random payload
flood -e -I 18A00010 -L r -D r                 # Command, random DLC and payload
flood -e -I i -L r -D r                        # foreign extended IDs 0, 1, 2, ...
flood -I r -L r -D r                           # random standard IDs
sleep $((flood_s / 2))
alive "flood"
mem during
for p in $flood_pids; do
  wait "$p"
  vcan_untrack "$p"
done
alive "flood"
marker 02
fact flood_bus_frames $(($(tx_packets) - tx0))  # every frame on vcan0 in the window
fact cpu_flood_ticks $(($(cpu) - c0))
fact cpu_flood_ms $((($(date +%s%N) - t0) / 1000000))
wait_plan "$nodelog" 2 200 "plan for G1 after the flood"
sleep 0.5
mem after_flood

# Recovery: an obstacle W on the plan, then a new goal G2 (37,20,2).
marker 03
send 18A00012#1A10006003040A00  # appear (26,4,0)-(27,8,5)
wait_plan "$nodelog" 3 100 "detour around W"
sleep 0.3
send 18A00013#2550200000000010
wait_plan "$nodelog" 4 100 "plan for G2"
sleep 1.2
mem after_recovery

# 2a. Every send of the node refused with ENOBUFS; a replan meanwhile.
block_node_tx pfifo limit 0
marker 04
send 18A00010#0400000000000000  # replan
wait_plan "$nodelog" 5 100 "replan while blocked"
c0=$(cpu)
t0=$(date +%s%N)
sleep 2
fact clk_tck "$(getconf CLK_TCK)"
fact cpu_block_ticks $(($(cpu) - c0))
fact cpu_block_ms $((($(date +%s%N) - t0) / 1000000))
alive "TX blocked"
marker 05  # the end of the window in which nothing of the node's may appear
unfilter
fact enobufs_block "$(qdisc_drops 10:)"
unblock
sleep 1.2
mem after_block

# 2b. A trickle: tbf at 8 kbit/s (about 60 frames/s, burst 12) for the node.
block_node_tx tbf rate 8kbit burst 200 latency 1ms
marker 06
send 18A00010#0400000000000010  # replan: the whole plan again, new id
wait_plan "$nodelog" 6 100 "replan under tbf"
sleep 2.5
alive "TX trickle"
marker 07
unfilter
fact enobufs_tbf "$(qdisc_drops 10:)"
unblock
sleep 1.2  # one more status period: a DiagnosticsTx with the final TxDeferred
mem end

rc=0
stop_pid "$node_pid" INT || rc=$?
[ "$rc" = 0 ] || fail "auvplan-node (run 1) exited with $rc after SIGINT"
summary=$(grep 'stopped by signal' "$nodelog") || fail "no exit summary from auvplan-node"
fact node1_tx_deferred "$(echo "$summary" | sed -n 's/.* \([0-9]*\) tx deferred.*/\1/p')"

# ---- run 2: controller error frames -------------------------------------------
marker 0A
"$bin" "${node_args[@]}" >"$nodelog2" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
wait_plan "$nodelog2" 1 300 "run 2 start-up"
sleep 1
send 20000004#0020000000000000  # CAN_ERR_CRTL, TX error-passive
sleep 1.5
send 20000040#0000000000000000  # CAN_ERR_BUSOFF
# The restart frame is "lost": none comes for 1.8 s. vcan keeps its carrier,
# so the port's probe (one write per bus_off_probe_ms = 1 s while latched,
# the kernel takes it) must end the bus-off by itself.
sleep 1.8
alive "bus-off"
send 20000100#0000000000000000  # CAN_ERR_RESTARTED, late: changes nothing now
sleep 1.2
send 20000004#0040000000000000  # CAN_ERR_CRTL_ACTIVE
sleep 1.3  # one more status period: DiagnosticsRx counts all four
marker 0B
rc=0
stop_pid "$node_pid" INT || rc=$?
[ "$rc" = 0 ] || fail "auvplan-node (run 2) exited with $rc after SIGINT"
for w in "CAN error-passive" "CAN bus-off, sending paused" "CAN bus recovered"; do
  grep -q "$w" "$nodelog2" || fail "run 2: no '$w' in the node log"
done
summary=$(grep 'stopped by signal' "$nodelog2") || fail "no exit summary from auvplan-node (run 2)"
fact node2_tx_deferred "$(echo "$summary" | sed -n 's/.* \([0-9]*\) tx deferred.*/\1/p')"

sleep 0.2
stop_pid "$dump_pid"
echo "--- auvplan-node stderr (run 1)"
cat "$nodelog"
echo "--- auvplan-node stderr (run 2)"
cat "$nodelog2"
fact script_ms $((($(date +%s%N) - t_start) / 1000000))
vcan_python "$here/node_faults_check.py" "$dbc" "$scenario" "$dump" "$facts" || fail "checker"

# ---- run 3: killed and restarted (node_restart_check.py; CTest vcan_node_restart)
# A node (--idle, a boot counter file) plans the scenario's goal through a
# 1 kbit/s trickle and is killed with SIGKILL in the middle
# of that publication; a second node with the same counter file must come
# back idle with a new Epoch, plan again (PlanId 1) on the next
# position/Goal, and finish a plan it is publishing when SIGTERM comes.
dump3="$work/candump3.log"
nodelog3="$work/node3.log"
nodelog4="$work/node4.log"
epochf="$work/boot_count"
vcan_show "auvplan-node stderr (run 3, killed)" "$nodelog3"
vcan_show "auvplan-node stderr (run 4, restarted)" "$nodelog4"
vcan_show "candump -L $ifname (runs 3, 4)" "$dump3" 60
restart_args=("${node_args[@]}" --idle --epoch-file "$epochf" --drain-ms 8000)
position_goal() {  # VehiclePosition (2,5,2), then Goal (37,5,2): the Goal starts planning
  send 18A00011#0214200000000000
  send 18A00013#2514200000000000
}
candump_start "$ifname,18A00020:1FFFFFF0,18DA0F00:1FFFFF00" "$dump3"
block_node_tx tbf rate 1kbit burst 200 latency 1ms
marker 0C
"$bin" "${restart_args[@]}" >"$nodelog3" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
wait_for "$nodelog3" "epoch 1$" 100 "$node_pid" || fail "run 3: no 'epoch 1' in the start-up line"
sleep 0.3
position_goal
wait_plan "$nodelog3" 1 200 "run 3 plan 1"
sleep 0.6  # about 9 of its frames are out
kill -KILL "$node_pid"
wait "$node_pid" 2>/dev/null
vcan_untrack "$node_pid"
marker 0D
unfilter
unblock
sleep 0.3
marker 0E
"$bin" "${restart_args[@]}" >"$nodelog4" 2>&1 &
node_pid=$!
vcan_track "$node_pid"
wait_for "$nodelog4" "epoch 2$" 100 "$node_pid" || fail "run 4: no 'epoch 2' in the start-up line"
sleep 1.2  # idle heartbeats
marker 0F
position_goal
wait_plan "$nodelog4" 1 200 "run 4 plan 1"
sleep 0.3
# SIGTERM while a replan goes out through a 2 kbit/s trickle (a plan of 65
# waypoints takes a few seconds; --drain-ms 8000 leaves room for TCG)
block_node_tx tbf rate 2kbit burst 200 latency 1ms
marker 10
send 18A00010#0400000000000000  # replan: the whole plan again, PlanId 2
wait_plan "$nodelog4" 2 100 "run 4 replan"
rc=0
kill -TERM "$node_pid"
marker 11
wait "$node_pid" || rc=$?
vcan_untrack "$node_pid"
[ "$rc" = 0 ] || fail "auvplan-node (run 4) exited with $rc after SIGTERM"
grep -q "publication finished after" "$nodelog4" || fail "run 4: no 'publication finished' after SIGTERM"
unfilter
unblock
marker 12
sleep 0.2
stop_pid "$dump_pid"
echo "--- auvplan-node stderr (run 3, killed)"
cat "$nodelog3"
echo "--- auvplan-node stderr (run 4, restarted)"
cat "$nodelog4"
vcan_python "$here/node_restart_check.py" "$dbc" "$scenario" "$dump3" || fail "restart checker"
pass
